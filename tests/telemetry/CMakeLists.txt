# The telemetry parser, the line assembler and the CSV log (host/telemetry).
lazo_test(telemetry_tests telemetry_parser_test.cpp LIBS lazo_telemetry)
