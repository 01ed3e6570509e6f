# A value holding a line break (a blank line inside a quoted scalar folds to "\n") is echoed into the
# error report unescaped, so one error spans several lines (fuzz_campaign; orch-bugs.md).
campaign: newline
scene: "inclin

  e"
params: {theta: "20

  deg"}
