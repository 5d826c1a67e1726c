-- Pose in the shape space (issue 15). A template carries its articulated rig: the major joints,
-- their centres as combinations of vertices, and the skin weights on them (bodyspace's rig
-- format, little-endian; NULL for templates stored before this migration, until an import
-- with the template's data fills it).
ALTER TABLE templates ADD COLUMN rig BLOB;
-- Each fit's estimated pose: its placement (axis-angle rotation, radians; translation, metres)
-- and the rotation of each rig joint (axis-angle in the template's rest world axes), so that
-- the fit is its unposed body reposed. residual_m: what of the fit the posed template did not
-- explain (its shape).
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
CREATE TABLE fit_joint_rotations (
  fit_id INTEGER NOT NULL REFERENCES fit_poses (fit_id) ON DELETE CASCADE,
  joint  TEXT NOT NULL CHECK (length(joint) > 0),
  x      REAL NOT NULL,
  y      REAL NOT NULL,
  z      REAL NOT NULL,
  PRIMARY KEY (fit_id, joint)
) WITHOUT ROWID;
-- Named landmark sets (a scanning lab's own marker names: name -> template vertex), so that
-- markers named the lab's way fit without a file beside every command.
CREATE TABLE landmark_sets (
  name        TEXT PRIMARY KEY CHECK (length(name) > 0),
  template_id INTEGER NOT NULL REFERENCES templates (id),
  landmarks   TEXT NOT NULL CHECK (json_valid(landmarks)),  -- [{"name":..,"vertex":..,"description":..}]
  created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
