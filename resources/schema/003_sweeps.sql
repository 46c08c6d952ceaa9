-- Schema step 3: design studies (sweeps). A sweep is its canonical definition
-- (base study, varied parameters, design, outputs) and one row per run of the
-- design; a run that finished links to the simulation that holds its study
-- JSON and results, so each run opens in the workbench like any simulation.
-- A sweep is recognised by definition_hash, so running it again resumes it.

CREATE TABLE sweeps (
  id INTEGER PRIMARY KEY,
  project_id INTEGER NOT NULL REFERENCES projects(id) ON DELETE CASCADE,
  study_id INTEGER REFERENCES studies(id) ON DELETE SET NULL,
  name TEXT NOT NULL,
  definition_hash TEXT NOT NULL,
  definition_json TEXT NOT NULL,
  design TEXT NOT NULL CHECK (design IN ('full_factorial', 'latin_hypercube')),
  run_count INTEGER NOT NULL,
  notes TEXT NOT NULL DEFAULT '',
  created_at TEXT NOT NULL,
  UNIQUE (project_id, definition_hash)
);

-- status: pending (not run, or handed back after a cancel or a lost worker),
-- running (handed out), done (simulation_id holds the results), failed (error).
CREATE TABLE sweep_runs (
  id INTEGER PRIMARY KEY,
  sweep_id INTEGER NOT NULL REFERENCES sweeps(id) ON DELETE CASCADE,
  run_index INTEGER NOT NULL,
  parameters_json TEXT NOT NULL,
  status TEXT NOT NULL CHECK (status IN ('pending', 'running', 'done', 'failed')),
  simulation_id INTEGER REFERENCES simulations(id) ON DELETE SET NULL,
  outputs_json TEXT NOT NULL DEFAULT '{}',
  error TEXT NOT NULL DEFAULT '',
  attempts INTEGER NOT NULL DEFAULT 0,
  worker TEXT NOT NULL DEFAULT '',
  wall_time_s REAL,
  finished_at TEXT,
  UNIQUE (sweep_id, run_index)
);

CREATE INDEX idx_sweep_runs_sweep ON sweep_runs(sweep_id, status);
