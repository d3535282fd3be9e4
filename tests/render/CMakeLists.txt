# tests/render - the ray caster of `quadcheck render`: the batch combine rule,
# the scene format and its errors, the pictures.
quadcheck_add_test(NAME test_render SOURCES test_render.cpp LIBS quadcheck::render quadcheck::vectors LABELS unit)
# The command end to end: the PNGs, and a bad scene file: one line naming
# FILE:LINE, exit status 2, no output folder.
add_test(NAME render_cli
         COMMAND bash -c "set -e; rm -rf \"$1\"; mkdir -p \"$1\"; \"$0\" render --size 24x16 --out-dir \"$1/ok\" | grep -q 'batch'; for f in render.json render-kernel.png render-truth.png render-error.png render.png; do test -s \"$1/ok/$f\"; done; printf 'sphere 0 0 0 1\\nsphere 0 0 zero 1\\n' > \"$1/bad.scene\"; set +e; \"$0\" render --scene \"$1/bad.scene\" --out-dir \"$1/bad\" 2> \"$1/err\"; rc=$?; set -e; test $rc -eq 2; test $(wc -l < \"$1/err\") -eq 1; grep -q 'bad.scene:2:' \"$1/err\"; test ! -e \"$1/bad\""
                 $<TARGET_FILE:quadcheck> ${CMAKE_CURRENT_BINARY_DIR}/render-cli)
set_tests_properties(render_cli PROPERTIES LABELS unit TIMEOUT 120)
