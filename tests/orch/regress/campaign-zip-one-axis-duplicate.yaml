# A zip group of one axis skipped every duplicate check (campaign.c validate, after f1d6f5f: the per-axis
# check is left out for zipped axes, the tuple check ran only for groups of two or more axes), so this
# campaign planned two jobs with the same hash (`sweep plan`: "2 new"; `sweep add`: "1 new, 1 pending",
# one row). Expected: exit 2, "duplicate entry 2 of the zip group starting at axis 'kn'" (1e5 and 100000 are
# one value once canonicalised). Found by a fuzz_campaign variant that also checks that job hashes are
# unique (docs/hardening.md finding 18).
campaign: zip-one-axis
scene: incline
axes:
  kn: [1e5, 100000]
zip: [[kn]]
