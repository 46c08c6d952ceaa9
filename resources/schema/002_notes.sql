-- Schema step 2: free-text notes on simulations and comparisons, as studies
-- and experiments have.
ALTER TABLE simulations ADD COLUMN notes TEXT NOT NULL DEFAULT '';
ALTER TABLE comparisons ADD COLUMN notes TEXT NOT NULL DEFAULT '';
