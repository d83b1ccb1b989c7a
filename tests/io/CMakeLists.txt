# host/io: the atomic writer every output goes through.
lazo_test(io_test atomic_file_test.cpp LIBS lazo_io)
