# A config with a misspelt key: `airhunt run --config` must refuse it and name it.
mission:
  bogus_key: 3
