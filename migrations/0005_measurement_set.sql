-- The measurement set after ISO 8559-1 and ISO 7250-1 (issue 18, data/measurements.json): the
-- stored measurements are the same definitions, taken by the same code, as `bodyspace measure`
-- and the query language's measure(). A girth's level is now found from the body's shape (the
-- waist is the trunk's narrowest girth between the iliac crests and the ribs), no longer at
-- template vertices, so the values stored before are not this set's: they are dropped with
-- the table, which comes back with a column for each of the set; `db migrate` takes them again.
DROP VIEW bodies;
DROP TRIGGER fit_measurements_stale;
DROP TABLE fit_measurements;
CREATE TABLE fit_measurements (
  fit_id             INTEGER PRIMARY KEY REFERENCES fits (id) ON DELETE CASCADE,
  surface_area_m2    REAL,
  volume_m3          REAL,
  stature_m          REAL,
  cervicale_height_m REAL,
  acromion_height_m  REAL,
  waist_height_m     REAL,
  hip_height_m       REAL,
  crotch_height_m    REAL,
  knee_height_m      REAL,
  neck_girth_m       REAL,
  chest_girth_m      REAL,
  underbust_girth_m  REAL,
  waist_girth_m      REAL,
  high_hip_girth_m   REAL,
  hip_girth_m        REAL,
  thigh_girth_m      REAL,
  knee_girth_m       REAL,
  calf_girth_m       REAL,
  ankle_girth_m      REAL,
  upper_arm_girth_m  REAL,
  elbow_girth_m      REAL,
  wrist_girth_m      REAL,
  head_girth_m       REAL,
  shoulder_breadth_m REAL,
  across_back_m      REAL,
  arm_length_m       REAL,
  back_length_m      REAL,
  crotch_length_m    REAL,
  measured_at        TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE TRIGGER fit_measurements_stale AFTER UPDATE OF positions ON fits
BEGIN
  DELETE FROM fit_measurements WHERE fit_id = NEW.id;
END;
CREATE INDEX fit_measurements_stature ON fit_measurements (stature_m);
CREATE INDEX fit_measurements_waist ON fit_measurements (waist_girth_m);
-- The bodies view, with the whole set (in data/measurements.json's order).
CREATE VIEW bodies AS
SELECT s.id AS subject_id, s.external_id AS subject, s.sex, s.age_years, s.height_m, s.weight_kg,
       s.weight_kg / (s.height_m * s.height_m) AS bmi, s.ethnicity, s.attributes,
       f.id AS fit_id, f.template_id, f.method, f.max_error_m, f.created_at AS fitted_at,
       m.surface_area_m2, m.volume_m3,
       m.stature_m, m.cervicale_height_m, m.acromion_height_m, m.waist_height_m, m.hip_height_m, m.crotch_height_m,
       m.knee_height_m,
       m.neck_girth_m, m.chest_girth_m, m.underbust_girth_m, m.waist_girth_m, m.high_hip_girth_m, m.hip_girth_m,
       m.thigh_girth_m, m.knee_girth_m, m.calf_girth_m, m.ankle_girth_m, m.upper_arm_girth_m, m.elbow_girth_m,
       m.wrist_girth_m, m.head_girth_m,
       m.shoulder_breadth_m, m.across_back_m, m.arm_length_m, m.back_length_m, m.crotch_length_m
FROM subjects s
JOIN fits f ON f.id = (SELECT max(id) FROM fits WHERE subject_id = s.id)
LEFT JOIN fit_measurements m ON m.fit_id = f.id;
