-- The cervicale (issue 18) was taken a third of the way up the back's midline profile from the
-- upper back's hump to the nape: on the upper back's slope, 6 cm below the seventh cervical
-- vertebra and below the acromion. It is now taken four fifths of the way, where the back turns
-- up into the nape (0.864 of stature on average, as ANSUR II's cervicale heights are). The
-- stored cervicale heights and back lengths (which run from the cervicale) are not this set's:
-- they are dropped with the rest of each fit's row; `db migrate` takes them again.
DELETE FROM fit_measurements;
