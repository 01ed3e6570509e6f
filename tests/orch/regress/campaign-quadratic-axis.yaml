# 10000 values on one axis: validate() checks duplicates pairwise (campaign.c:788-790, O(n^2) canon_double
# calls), about a minute here; 1e7 values (the MAX_AXIS_VALUES limit) would take years (orch-bugs.md).
campaign: quadratic
scene: incline
axes:
  Nc: {range: [0, 9999, 1]}
