-- Four levels of the measurement set (issue 18) are now found more steadily, so the values
-- stored before are not this set's:
-- - the chest at the bust point, where the chest reaches furthest forward (no longer its
--   widest girth below the armpits, which a fit's webbed armpits widened);
-- - the underbust's fold, searched clear of its window's ends;
-- - flat extremes (the waist, the hip, the calf, the wrist) at the middle of the levels
--   within a millimetre of the extreme, not at the extreme itself, which wandered with every
--   millimetre of a fit's noise.
-- They are dropped; `db migrate` takes them again (what it does for any fit without them).
DELETE FROM fit_measurements;
