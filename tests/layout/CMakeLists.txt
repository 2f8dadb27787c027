# The project's layout (LABELS layout): the include rule of docs/architecture.md holds over the
# tree, and its check refuses forbidden includes (on small trees of its own).
add_test(NAME layout.include_rule
  COMMAND bash ${SUREFOOT_SOURCE_ROOT}/scripts/check-includes.sh ${SUREFOOT_SOURCE_ROOT})
add_test(NAME layout.include_rule_refuses_forbidden_includes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/include_rule_test.sh
          ${SUREFOOT_SOURCE_ROOT}/scripts/check-includes.sh)
set_tests_properties(layout.include_rule layout.include_rule_refuses_forbidden_includes
  PROPERTIES LABELS layout TIMEOUT 120)
