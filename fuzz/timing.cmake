# fuzz_schedule: arbitrary bytes into the lnss-schedule/1 reader, then the tracking plan and a
# short filter run over what parses. Seeds: fuzz/seeds/schedule/.
lnss_add_fuzzer(schedule SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_schedule.cpp LINKS lnss::timing)
