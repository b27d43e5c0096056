# Command-line checks of what a newcomer meets first (label "cli").
if(NOT TARGET sutura)
  return()
endif()
# The README's override example works as written.
sutura_cli_test(readme.set_example EXIT 0 ARGS "check|${SUTURA_SOURCE_SCENES}/block_gravity.xml|--set|gravity/tissue.youngModulus=2000"
  TEXT "block")
# A type name where the component's name belongs: the message names the component.
sutura_cli_test(set.type_name EXIT 1 ARGS "check|${SUTURA_SOURCE_SCENES}/block_gravity.xml|--set|gravity/NeoHookean.youngModulus=2000"
  TEXT "the NeoHookean there is named 'tissue': --set gravity/tissue.youngModulus=2000")
