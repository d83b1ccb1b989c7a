# LTI library tests: closed forms and published values.
lazo_test(lti_test polynomial_test.cpp transfer_function_test.cpp conversions_test.cpp
          discretize_test.cpp frequency_response_test.cpp simulation_test.cpp root_locus_test.cpp
          LIBS lazo_lti lazo_analysis lazo_plant)
