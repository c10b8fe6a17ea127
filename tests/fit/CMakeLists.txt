facexfer_add_test(fit_tests LABELS "fit" SOURCES fit_test.cpp LIBS facexfer_fit)
