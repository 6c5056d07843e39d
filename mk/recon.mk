# mk/recon.mk - Hartley's tables (tools/hartley_tables; part of `make bench`).
#
#   make tables              Tables 1 and 2 (50 scenes per noise level) and
#                            the Oxford house, plot in build/tables.svg
#   make tables RUNS=10      fewer scenes
# Figures: docs/bench/recon.md.  Built by the Makefile's tool rule.

RUNS ?= 50
.PHONY: tables
tables: $(BUILD)/tools/hartley_tables
	$< --runs $(RUNS) --data $(MVG_DATA) --svg build/tables.svg
bench:: tables
