# Affinity between target categories and what an image shows, read by sim::SimulatedVlm for
# Task 1 (semantic value inference, paper §IV-B-1) and Task 0 (related categories).
#
#   surfaces: how likely an image dominated by that surface class is to contain the category,
#             in [0, 1]; classes not listed get default_surface_affinity.
#   related:  other categories whose presence in an image makes the target more likely nearby
#             (Task 1 bonus) and that a model would name for the instruction (Task 0), in [0, 1].
#
# Written by hand from common sense and the catalogue's placement rules (world/catalog.cpp):
# the allowed surfaces score 0.85-1.0, surfaces next to them 0.3-0.6, unrelated ones the default.
# Buildings, trees, lamp posts and fences are context, not places to stand, and stay low.
# Every catalogue category must have an entry (the loader checks it).

default_surface_affinity: 0.05

categories:
  car:
    surfaces: {road: 0.9, parking: 0.95, sidewalk: 0.25, building: 0.1, lamp_post: 0.15}
    related: {truck: 0.5, bus: 0.3, traffic_cone: 0.3}
  truck:
    surfaces: {road: 0.9, parking: 0.9, sidewalk: 0.2, building: 0.1}
    related: {car: 0.5, bus: 0.3, dumpster: 0.3}
  bus:
    surfaces: {road: 0.95, sidewalk: 0.3, parking: 0.3, lamp_post: 0.15}
    related: {car: 0.4, truck: 0.3, phone_booth: 0.2}
  motorcycle:
    surfaces: {road: 0.85, parking: 0.85, sidewalk: 0.6}
    related: {car: 0.4, bicycle: 0.3, scooter: 0.3}
  bicycle:
    surfaces: {sidewalk: 0.85, plaza: 0.85, parking: 0.8, road: 0.35, dirt_path: 0.4, grass: 0.2}
    related: {bench: 0.3, scooter: 0.3, trash_bin: 0.2}
  scooter:
    surfaces: {sidewalk: 0.9, plaza: 0.9, road: 0.3, parking: 0.4}
    related: {bicycle: 0.4, bench: 0.2}
  traffic_cone:
    surfaces: {road: 0.9, parking: 0.85, sidewalk: 0.3}
    related: {car: 0.3, truck: 0.3}
  boat:
    surfaces: {water: 0.95, bridge_deck: 0.3, beach: 0.3, fence: 0.1}
    related: {bridge: 0.5, kayak: 0.3, jet_ski: 0.3}
  kayak:
    surfaces: {water: 0.9, beach: 0.85, bridge_deck: 0.2}
    related: {boat: 0.4, surfboard: 0.3}
  jet_ski:
    surfaces: {water: 0.95, beach: 0.3}
    related: {boat: 0.4, kayak: 0.3}
  tent:
    surfaces: {beach: 0.9, grass: 0.85, forest_floor: 0.85, dirt_path: 0.4, garden: 0.35, tree: 0.2}
    related: {beach_umbrella: 0.5, picnic_table: 0.4, barbecue_grill: 0.3}
  beach_umbrella:
    surfaces: {beach: 0.95, plaza: 0.8, water: 0.15}
    related: {beach_chair: 0.6, surfboard: 0.4, tent: 0.3}
  beach_chair:
    surfaces: {beach: 0.95, garden: 0.8, water: 0.15}
    related: {beach_umbrella: 0.6, pool: 0.4, surfboard: 0.3}
  surfboard:
    surfaces: {beach: 0.95, water: 0.35}
    related: {beach_umbrella: 0.4, kayak: 0.3, beach_chair: 0.3}
  bench:
    surfaces: {sidewalk: 0.85, plaza: 0.85, grass: 0.85, dirt_path: 0.4, garden: 0.3}
    related: {trash_bin: 0.5, planter: 0.3, statue: 0.3}
  trash_bin:
    surfaces: {sidewalk: 0.9, plaza: 0.85, parking: 0.85, road: 0.45, lamp_post: 0.3}
    related: {bench: 0.5, dumpster: 0.4, mailbox: 0.3}
  fire_hydrant:
    surfaces: {sidewalk: 0.95, road: 0.4, lamp_post: 0.2}
    related: {mailbox: 0.3, trash_bin: 0.3}
  mailbox:
    surfaces: {sidewalk: 0.9, garden: 0.85, road: 0.3, building: 0.2}
    related: {trash_bin: 0.3, fire_hydrant: 0.3}
  phone_booth:
    surfaces: {sidewalk: 0.9, plaza: 0.9, road: 0.3}
    related: {bench: 0.3, bus: 0.2, trash_bin: 0.3}
  pool:
    surfaces: {garden: 0.95, roof: 0.15, building: 0.15}
    related: {beach_chair: 0.5, trampoline: 0.3, barbecue_grill: 0.3}
  picnic_table:
    surfaces: {grass: 0.9, forest_floor: 0.85, beach: 0.85, dirt_path: 0.4}
    related: {barbecue_grill: 0.5, tent: 0.4, bench: 0.3}
  swing_set:
    surfaces: {garden: 0.9, grass: 0.9}
    related: {playground_slide: 0.7, trampoline: 0.3, bench: 0.2}
  playground_slide:
    surfaces: {garden: 0.9, grass: 0.9}
    related: {swing_set: 0.7, trampoline: 0.3, bench: 0.2}
  trampoline:
    surfaces: {garden: 0.95, grass: 0.3}
    related: {swing_set: 0.4, pool: 0.3, playground_slide: 0.3}
  barbecue_grill:
    surfaces: {garden: 0.9, beach: 0.85, grass: 0.85, forest_floor: 0.3}
    related: {picnic_table: 0.5, pool: 0.3, tent: 0.3}
  statue:
    surfaces: {plaza: 0.9, grass: 0.85, sidewalk: 0.3}
    related: {fountain: 0.5, bench: 0.3, planter: 0.3}
  fountain:
    surfaces: {plaza: 0.95, grass: 0.3, sidewalk: 0.3}
    related: {statue: 0.5, bench: 0.4, planter: 0.3}
  solar_panel:
    surfaces: {roof: 0.95, building: 0.4}
    related: {ac_unit: 0.5, satellite_dish: 0.4}
  ac_unit:
    surfaces: {roof: 0.95, building: 0.4}
    related: {solar_panel: 0.4, satellite_dish: 0.4}
  satellite_dish:
    surfaces: {roof: 0.95, building: 0.4}
    related: {ac_unit: 0.4, solar_panel: 0.4}
  bridge:
    surfaces: {water: 0.9, bridge_deck: 0.95, road: 0.2, fence: 0.2}
    related: {boat: 0.5, kayak: 0.3}
  dumpster:
    surfaces: {parking: 0.9, sidewalk: 0.85, road: 0.35, building: 0.2}
    related: {trash_bin: 0.5, truck: 0.3}
  planter:
    surfaces: {plaza: 0.9, sidewalk: 0.85, garden: 0.3}
    related: {bench: 0.4, statue: 0.3, fountain: 0.3}
