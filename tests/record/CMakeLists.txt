# The controller record's JSON (host/record/record_json): round trips and refusals.
lazo_test(record_test record_json_test.cpp LIBS lazo_record)
