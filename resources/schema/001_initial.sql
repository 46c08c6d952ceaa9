-- Schema step 1: everything a user does in one project file.
-- Samples are stored as little-endian float64 blobs, never one row per sample.
-- Applied in one transaction together with PRAGMA user_version = 1.

CREATE TABLE projects (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  notes TEXT NOT NULL DEFAULT '',
  created_at TEXT NOT NULL,
  app_version TEXT NOT NULL
);

-- One row per study; the full study JSON, its schemes inside it under "schemes".
CREATE TABLE studies (
  id INTEGER PRIMARY KEY,
  project_id INTEGER NOT NULL REFERENCES projects(id) ON DELETE CASCADE,
  name TEXT NOT NULL,
  notes TEXT NOT NULL DEFAULT '',
  study_json TEXT NOT NULL,
  created_at TEXT NOT NULL
);

-- The schemes of a study, listed for the project tree (the patches stay in study_json).
CREATE TABLE study_schemes (
  id INTEGER PRIMARY KEY,
  study_id INTEGER NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
  scheme_key TEXT NOT NULL,
  name TEXT NOT NULL,
  description TEXT NOT NULL DEFAULT '',
  UNIQUE (study_id, scheme_key)
);

CREATE TABLE experiments (
  id INTEGER PRIMARY KEY,
  project_id INTEGER NOT NULL REFERENCES projects(id) ON DELETE CASCADE,
  name TEXT NOT NULL,
  rig TEXT NOT NULL DEFAULT '',
  scheme TEXT NOT NULL DEFAULT '',
  date TEXT NOT NULL DEFAULT '',
  operator TEXT NOT NULL DEFAULT '',
  notes TEXT NOT NULL DEFAULT '',
  metadata_json TEXT NOT NULL DEFAULT '{}',
  created_at TEXT NOT NULL
);

CREATE TABLE trials (
  id INTEGER PRIMARY KEY,
  experiment_id INTEGER NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
  number INTEGER NOT NULL,
  source_file TEXT NOT NULL DEFAULT '',
  angle_source TEXT NOT NULL DEFAULT '',
  metadata_json TEXT NOT NULL DEFAULT '{}'
);

CREATE TABLE trial_channels (
  id INTEGER PRIMARY KEY,
  trial_id INTEGER NOT NULL REFERENCES trials(id) ON DELETE CASCADE,
  name TEXT NOT NULL,
  unit TEXT NOT NULL,
  sample_rate_hz REAL NOT NULL,
  start_time_s REAL NOT NULL DEFAULT 0,
  sample_count INTEGER NOT NULL,
  samples BLOB NOT NULL,
  UNIQUE (trial_id, name)
);

-- Wear measured on the rig: a table of maximum depths by region or a height map.
CREATE TABLE wear_measurements (
  id INTEGER PRIMARY KEY,
  experiment_id INTEGER NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
  kind TEXT NOT NULL CHECK (kind IN ('regions', 'height_map')),
  source_file TEXT NOT NULL DEFAULT '',
  metadata_json TEXT NOT NULL DEFAULT '{}',
  data_json TEXT NOT NULL,
  max_depth_m REAL
);

CREATE TABLE simulations (
  id INTEGER PRIMARY KEY,
  project_id INTEGER NOT NULL REFERENCES projects(id) ON DELETE CASCADE,
  study_id INTEGER REFERENCES studies(id) ON DELETE SET NULL,
  scheme_key TEXT NOT NULL DEFAULT '',
  name TEXT NOT NULL,
  status TEXT NOT NULL CHECK (status IN ('queued', 'running', 'done', 'failed', 'cancelled')),
  study_json TEXT NOT NULL,
  engine_version TEXT NOT NULL DEFAULT '',
  solver_settings_json TEXT NOT NULL DEFAULT '{}',
  wall_time_s REAL,
  log TEXT NOT NULL DEFAULT '',
  created_at TEXT NOT NULL,
  finished_at TEXT
);

CREATE TABLE simulation_channels (
  id INTEGER PRIMARY KEY,
  simulation_id INTEGER NOT NULL REFERENCES simulations(id) ON DELETE CASCADE,
  name TEXT NOT NULL,
  unit TEXT NOT NULL,
  sample_rate_hz REAL NOT NULL,
  start_time_s REAL NOT NULL DEFAULT 0,
  sample_count INTEGER NOT NULL,
  samples BLOB NOT NULL,
  UNIQUE (simulation_id, name)
);

CREATE TABLE wear_maps (
  id INTEGER PRIMARY KEY,
  simulation_id INTEGER NOT NULL REFERENCES simulations(id) ON DELETE CASCADE,
  name TEXT NOT NULL,
  surface TEXT NOT NULL,
  rows INTEGER NOT NULL,
  columns INTEGER NOT NULL,
  depth_m BLOB NOT NULL
);

CREATE TABLE comparisons (
  id INTEGER PRIMARY KEY,
  project_id INTEGER NOT NULL REFERENCES projects(id) ON DELETE CASCADE,
  name TEXT NOT NULL,
  experiment_id INTEGER REFERENCES experiments(id) ON DELETE SET NULL,
  statistics_json TEXT NOT NULL DEFAULT '{}',
  created_at TEXT NOT NULL
);

CREATE TABLE comparison_simulations (
  comparison_id INTEGER NOT NULL REFERENCES comparisons(id) ON DELETE CASCADE,
  simulation_id INTEGER NOT NULL REFERENCES simulations(id) ON DELETE CASCADE,
  PRIMARY KEY (comparison_id, simulation_id)
);

CREATE TABLE reports (
  id INTEGER PRIMARY KEY,
  project_id INTEGER NOT NULL REFERENCES projects(id) ON DELETE CASCADE,
  comparison_id INTEGER REFERENCES comparisons(id) ON DELETE SET NULL,
  name TEXT NOT NULL,
  format TEXT NOT NULL DEFAULT 'pdf',
  content BLOB,
  created_at TEXT NOT NULL
);

CREATE INDEX idx_trials_experiment ON trials(experiment_id);
CREATE INDEX idx_trial_channels_trial ON trial_channels(trial_id);
CREATE INDEX idx_simulation_channels_sim ON simulation_channels(simulation_id);
CREATE INDEX idx_wear_maps_sim ON wear_maps(simulation_id);
CREATE INDEX idx_simulations_status ON simulations(status);
