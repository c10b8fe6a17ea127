facexfer_add_test(fit_tests LABELS "fit" SOURCES refine_similarity_test.cpp outline_pairs_test.cpp fit_template_test.cpp LIBS facexfer_fit)
