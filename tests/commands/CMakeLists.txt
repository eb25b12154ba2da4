objscan_test(commands_test SOURCES option_table_test.cpp settings_test.cpp DEPS objscan::commands)
