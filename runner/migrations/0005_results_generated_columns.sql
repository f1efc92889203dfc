-- Schema 5: the results columns are generated from summary.schema.json, named by their
-- dotted paths in the summary. The energy fractions of schemas 1 to 4 keep their values
-- under their new names; then the hook appends every generated column the table lacks
-- and fills it from each row's summary_json, as ingest would.
ALTER TABLE results RENAME COLUMN energy_fraction_normal TO "energy_fraction.normal";
ALTER TABLE results RENAME COLUMN energy_fraction_tangential TO "energy_fraction.tangential";
ALTER TABLE results RENAME COLUMN energy_fraction_rolling TO "energy_fraction.rolling";
ALTER TABLE results RENAME COLUMN energy_fraction_twisting TO "energy_fraction.twisting";
-- hook: generated_result_columns
