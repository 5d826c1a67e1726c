-- Rounds of coregistration (issue 35, `bodyspace db register`): each round builds a model of
-- each sex from the newest fits of the scanned subjects, refits every one of their scans with
-- it as the prior, and stores the new fits beside the old (the newest is the subject's body).
-- A round's row is written before its first refit, so a round that is killed is finished by
-- the next run; its report is written when its last subject is refitted.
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
CREATE UNIQUE INDEX registration_round_fits_subject ON registration_round_fits (round, subject_id);
