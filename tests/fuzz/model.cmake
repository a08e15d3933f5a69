# Model-table loader and algorithms under libFuzzer (docs/model.md).
walkreach_fuzz_target(fuzz_model_table fuzz_model_table.cpp LIBS wr_model wr_tables wr_common RUNS 100000)
