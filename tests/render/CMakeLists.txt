facexfer_add_test(render_tests LABELS "render" SOURCES camera_test.cpp offscreen_renderer_test.cpp visible_inside_out_test.cpp zbuffer_test.cpp LIBS facexfer_render)
