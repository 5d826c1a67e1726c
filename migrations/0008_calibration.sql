-- Calibration as ISO 20685-1 practises it (issue 35, `bodyspace calibrate`): from people
-- measured both ways (the stored measurements and a reference: a tape, a reference body), each
-- measurement's bias (stored minus reference) with its 95 % interval. The stored measurements
-- stay as they were taken; `calibrated_bodies` is `bodies` with each calibrated measurement's
-- bias taken off, so measurements stored later are calibrated too. Each calibration is kept
-- (where its reference came from, and its report); the measurement's row names the one in
-- force.
CREATE TABLE calibrations (
  id             INTEGER PRIMARY KEY,
  reference_path TEXT NOT NULL,
  reference_hash TEXT NOT NULL,      -- FNV-1a 64 of the reference file's bytes (hex)
  people         INTEGER NOT NULL CHECK (people >= 0),    -- the people the biases come from
  held_out       INTEGER NOT NULL CHECK (held_out >= 0),  -- the people kept out, to judge them
  report         TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(report)),
  created_at     TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE TABLE measurement_calibrations (
  measurement    TEXT PRIMARY KEY CHECK (length(measurement) > 0),  -- fit_measurements' column
  calibration_id INTEGER NOT NULL REFERENCES calibrations (id),
  bias_m         REAL NOT NULL,      -- the mean of stored minus reference
  ci95_half_m    REAL NOT NULL CHECK (ci95_half_m >= 0),
  sd_m           REAL NOT NULL CHECK (sd_m >= 0),
  people         INTEGER NOT NULL CHECK (people >= 2)
) WITHOUT ROWID;
CREATE VIEW calibrated_bodies AS
SELECT b.subject_id, b.subject, b.sex, b.age_years, b.height_m, b.weight_kg, b.bmi, b.ethnicity, b.attributes,
       b.fit_id, b.template_id, b.method, b.max_error_m, b.fitted_at, b.surface_area_m2, b.volume_m3,
       b.stature_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'stature_m'), 0) AS stature_m,
       b.cervicale_height_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'cervicale_height_m'), 0) AS cervicale_height_m,
       b.acromion_height_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'acromion_height_m'), 0) AS acromion_height_m,
       b.waist_height_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'waist_height_m'), 0) AS waist_height_m,
       b.hip_height_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'hip_height_m'), 0) AS hip_height_m,
       b.crotch_height_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'crotch_height_m'), 0) AS crotch_height_m,
       b.knee_height_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'knee_height_m'), 0) AS knee_height_m,
       b.neck_girth_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'neck_girth_m'), 0) AS neck_girth_m,
       b.chest_girth_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'chest_girth_m'), 0) AS chest_girth_m,
       b.underbust_girth_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'underbust_girth_m'), 0) AS underbust_girth_m,
       b.waist_girth_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'waist_girth_m'), 0) AS waist_girth_m,
       b.high_hip_girth_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'high_hip_girth_m'), 0) AS high_hip_girth_m,
       b.hip_girth_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'hip_girth_m'), 0) AS hip_girth_m,
       b.thigh_girth_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'thigh_girth_m'), 0) AS thigh_girth_m,
       b.knee_girth_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'knee_girth_m'), 0) AS knee_girth_m,
       b.calf_girth_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'calf_girth_m'), 0) AS calf_girth_m,
       b.ankle_girth_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'ankle_girth_m'), 0) AS ankle_girth_m,
       b.upper_arm_girth_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'upper_arm_girth_m'), 0) AS upper_arm_girth_m,
       b.elbow_girth_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'elbow_girth_m'), 0) AS elbow_girth_m,
       b.wrist_girth_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'wrist_girth_m'), 0) AS wrist_girth_m,
       b.head_girth_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'head_girth_m'), 0) AS head_girth_m,
       b.shoulder_breadth_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'shoulder_breadth_m'), 0) AS shoulder_breadth_m,
       b.across_back_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'across_back_m'), 0) AS across_back_m,
       b.arm_length_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'arm_length_m'), 0) AS arm_length_m,
       b.back_length_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'back_length_m'), 0) AS back_length_m,
       b.crotch_length_m - coalesce((SELECT bias_m FROM measurement_calibrations WHERE measurement = 'crotch_length_m'), 0) AS crotch_length_m
FROM bodies b;

