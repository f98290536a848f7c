airhunt_test(NAME bench_suite SOURCES suite_test.cpp DEPS airhunt::bench)
airhunt_test(NAME bench_store SOURCES store_test.cpp DEPS airhunt::bench)
airhunt_test(NAME bench_runner SOURCES runner_test.cpp DEPS airhunt::bench LABELS unit concurrency)
airhunt_test(NAME bench_report SOURCES report_test.cpp DEPS airhunt::bench)
