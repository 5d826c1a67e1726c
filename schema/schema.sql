CREATE TABLE calibrations (
  id             INTEGER PRIMARY KEY,
  reference_path TEXT NOT NULL,
  reference_hash TEXT NOT NULL,      -- FNV-1a 64 of the reference file's bytes (hex)
  people         INTEGER NOT NULL CHECK (people >= 0),    -- the people the biases come from
  held_out       INTEGER NOT NULL CHECK (held_out >= 0),  -- the people kept out, to judge them
  report         TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(report)),
  created_at     TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);

CREATE TABLE fit_joint_rotations (
  fit_id INTEGER NOT NULL REFERENCES fit_poses (fit_id) ON DELETE CASCADE,
  joint  TEXT NOT NULL CHECK (length(joint) > 0),
  x      REAL NOT NULL,
  y      REAL NOT NULL,
  z      REAL NOT NULL,
  PRIMARY KEY (fit_id, joint)
) WITHOUT ROWID;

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

CREATE TABLE fit_poses (
  fit_id        INTEGER PRIMARY KEY REFERENCES fits (id) ON DELETE CASCADE,
  rotation_x    REAL NOT NULL,
  rotation_y    REAL NOT NULL,
  rotation_z    REAL NOT NULL,
  translation_x REAL NOT NULL,
  translation_y REAL NOT NULL,
  translation_z REAL NOT NULL,
  max_angle_deg REAL NOT NULL CHECK (max_angle_deg >= 0),
  residual_m    REAL NOT NULL CHECK (residual_m >= 0)
);

CREATE TABLE fits (
  id                INTEGER PRIMARY KEY,
  subject_id        INTEGER NOT NULL REFERENCES subjects (id) ON DELETE CASCADE,
  template_id       INTEGER NOT NULL REFERENCES templates (id),
  scan_id           INTEGER REFERENCES scans (id) ON DELETE SET NULL,
  positions         BLOB NOT NULL,  -- bodyspace body codec (Draco inside), template vertex order
  codec             TEXT NOT NULL CHECK (codec IN ('bsd1-template')),
  quantization_bits INTEGER NOT NULL CHECK (quantization_bits BETWEEN 1 AND 31),
  max_error_m       REAL NOT NULL CHECK (max_error_m >= 0),
  method            TEXT NOT NULL,  -- 'imported' (a body given as it is) or 'fit:fast', 'fit:lbfgsb'
  metrics           TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(metrics)),
  created_at        TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);

CREATE TABLE landmark_sets (
  name        TEXT PRIMARY KEY CHECK (length(name) > 0),
  template_id INTEGER NOT NULL REFERENCES templates (id),
  landmarks   TEXT NOT NULL CHECK (json_valid(landmarks)),  -- [{"name":..,"vertex":..,"description":..}]
  created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);

CREATE TABLE measurement_calibrations (
  measurement    TEXT PRIMARY KEY CHECK (length(measurement) > 0),  -- fit_measurements' column
  calibration_id INTEGER NOT NULL REFERENCES calibrations (id),
  bias_m         REAL NOT NULL,      -- the mean of stored minus reference
  ci95_half_m    REAL NOT NULL CHECK (ci95_half_m >= 0),
  sd_m           REAL NOT NULL CHECK (sd_m >= 0),
  people         INTEGER NOT NULL CHECK (people >= 2)
) WITHOUT ROWID;

CREATE TABLE models (
  id          INTEGER PRIMARY KEY,
  name        TEXT NOT NULL UNIQUE CHECK (length(name) > 0),
  template_id INTEGER NOT NULL REFERENCES templates (id),
  selection   TEXT NOT NULL,          -- the query that chose the members
  options     TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(options)),
  members     TEXT NOT NULL DEFAULT '[]' CHECK (json_valid(members)),  -- fit ids
  data        BLOB,                   -- mean, components, variances, features (the model issue's format)
  created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
, features TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(features)), component_count INTEGER NOT NULL DEFAULT 0 CHECK (component_count >= 0), member_count INTEGER NOT NULL DEFAULT 0 CHECK (member_count >= 0));

CREATE TABLE registration_round_fits (
  fit_id          INTEGER PRIMARY KEY REFERENCES fits (id) ON DELETE CASCADE,
  round           INTEGER NOT NULL REFERENCES registration_rounds (round),
  subject_id      INTEGER NOT NULL REFERENCES subjects (id) ON DELETE CASCADE,
  previous_fit_id INTEGER REFERENCES fits (id) ON DELETE SET NULL,  -- the fit the round's model was built from
  movement_m      REAL NOT NULL CHECK (movement_m >= 0),            -- mean vertex distance from it
  -- Triangles' areas against the template's, as factors >= 1 (either way) with the body's whole
  -- area scaled out: what a model's compactness won by piling vertices up shows as. That of the
  -- 99th-percentile triangle, and of the worst (a crumpled toe or finger: large in any fit).
  area_distortion                REAL NOT NULL CHECK (area_distortion >= 1),
  previous_area_distortion       REAL NOT NULL CHECK (previous_area_distortion >= 1),
  worst_area_distortion          REAL NOT NULL CHECK (worst_area_distortion >= 1),
  previous_worst_area_distortion REAL NOT NULL CHECK (previous_worst_area_distortion >= 1)
);

CREATE TABLE registration_rounds (
  round       INTEGER PRIMARY KEY CHECK (round >= 1),
  components  INTEGER NOT NULL CHECK (components >= 1),
  models      TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(models)),  -- {"F": model name, "M": ...}
  options     TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(options)),
  subjects    INTEGER NOT NULL CHECK (subjects >= 0),                 -- the subjects it refits
  report      TEXT CHECK (report IS NULL OR json_valid(report)),      -- NULL until it is finished
  started_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  finished_at TEXT
);

CREATE TABLE scans (
  id             INTEGER PRIMARY KEY,
  subject_id     INTEGER NOT NULL REFERENCES subjects (id) ON DELETE CASCADE,
  source_path    TEXT NOT NULL,
  source_hash    TEXT NOT NULL,      -- FNV-1a 64 of the file's bytes (hex)
  source_bytes   INTEGER NOT NULL CHECK (source_bytes >= 0),
  vertex_count   INTEGER NOT NULL CHECK (vertex_count >= 0),
  triangle_count INTEGER NOT NULL CHECK (triangle_count >= 0),
  markers        TEXT NOT NULL DEFAULT '[]' CHECK (json_valid(markers)),  -- [{"name":..,"x":..,"y":..,"z":..}]
  mesh           BLOB,               -- optionally the scan itself (Draco)
  created_at     TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);

CREATE TABLE subjects (
  id          INTEGER PRIMARY KEY,
  external_id TEXT NOT NULL UNIQUE CHECK (length(external_id) > 0),
  sex         TEXT NOT NULL CHECK (sex IN ('F', 'M')),
  age_years   REAL NOT NULL CHECK (age_years >= 0 AND age_years <= 120),
  height_m    REAL NOT NULL CHECK (height_m >= 0.4 AND height_m <= 2.6),
  weight_kg   REAL NOT NULL CHECK (weight_kg >= 2 AND weight_kg <= 400),
  ethnicity   TEXT,
  attributes  TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(attributes) AND json_type(attributes) = 'object'),
  created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);

CREATE TABLE templates (
  id              INTEGER PRIMARY KEY,
  name            TEXT NOT NULL UNIQUE CHECK (length(name) > 0),
  vertex_count    INTEGER NOT NULL CHECK (vertex_count > 0),
  triangle_count  INTEGER NOT NULL CHECK (triangle_count > 0),
  -- FNV-1a 64 of the triangles (hex): two databases share a template when these match.
  connectivity_hash TEXT NOT NULL,
  triangles       BLOB NOT NULL,   -- int32 little-endian, 3 a triangle
  rest_positions  BLOB NOT NULL,   -- float64 little-endian, 3 a vertex, metres: the codec's reference
  uvs             BLOB,            -- float32 little-endian, 2 a vertex, or NULL
  landmarks       TEXT NOT NULL DEFAULT '[]' CHECK (json_valid(landmarks)),  -- [{"name":..,"vertex":..}]
  regions         TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(regions)),    -- {"poor": [vertex ids]}
  created_at      TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')), rig BLOB,
  CHECK (length(triangles) = 12 * triangle_count),
  CHECK (length(rest_positions) = 24 * vertex_count),
  CHECK (uvs IS NULL OR length(uvs) = 8 * vertex_count)
);

CREATE INDEX fit_measurements_stature ON fit_measurements (stature_m);

CREATE INDEX fit_measurements_waist ON fit_measurements (waist_girth_m);

CREATE INDEX fits_subject ON fits (subject_id, id);

CREATE UNIQUE INDEX registration_round_fits_subject ON registration_round_fits (round, subject_id);

CREATE INDEX scans_subject ON scans (subject_id);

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

CREATE TRIGGER fit_measurements_stale AFTER UPDATE OF positions ON fits
BEGIN
  DELETE FROM fit_measurements WHERE fit_id = NEW.id;
END;

