facexfer_add_test(render_tests LABELS "render" SOURCES render_test.cpp LIBS facexfer_render)
