-- Stored measurements (issue 17): each fit's measurements, taken when it is stored (import,
-- populate, merge) or by `bodyspace db measure`, so that a survey's filters and aggregates
-- read columns instead of decoding 100,000 meshes. NULL where a measurement cannot be taken on
-- a body (a girth whose slice misses it). `db migrate` fills the table for the fits already
-- there. A fit whose positions change loses its row (the trigger), so no value outlives the
-- body it was taken on; `db measure` takes it again.
CREATE TABLE fit_measurements (
  fit_id          INTEGER PRIMARY KEY REFERENCES fits (id) ON DELETE CASCADE,
  stature_m       REAL,
  surface_area_m2 REAL,
  volume_m3       REAL,
  neck_girth_m    REAL,
  chest_girth_m   REAL,
  waist_girth_m   REAL,
  hip_girth_m     REAL,
  thigh_girth_m   REAL,
  calf_girth_m    REAL,
  measured_at     TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE TRIGGER fit_measurements_stale AFTER UPDATE OF positions ON fits
BEGIN
  DELETE FROM fit_measurements WHERE fit_id = NEW.id;
END;
-- What survey queries filter on by range. (No index on subjects: one on sex would select half
-- the rows, and a covering index would reorder every unordered SELECT over the bodies view.)
CREATE INDEX fit_measurements_stature ON fit_measurements (stature_m);
CREATE INDEX fit_measurements_waist ON fit_measurements (waist_girth_m);
-- The bodies view, with each body's measurements.
DROP VIEW bodies;
CREATE VIEW bodies AS
SELECT s.id AS subject_id, s.external_id AS subject, s.sex, s.age_years, s.height_m, s.weight_kg,
       s.weight_kg / (s.height_m * s.height_m) AS bmi, s.ethnicity, s.attributes,
       f.id AS fit_id, f.template_id, f.method, f.max_error_m, f.created_at AS fitted_at,
       m.stature_m, m.surface_area_m2, m.volume_m3, m.neck_girth_m, m.chest_girth_m, m.waist_girth_m,
       m.hip_girth_m, m.thigh_girth_m, m.calf_girth_m
FROM subjects s
JOIN fits f ON f.id = (SELECT max(id) FROM fits WHERE subject_id = s.id)
LEFT JOIN fit_measurements m ON m.fit_id = f.id;
