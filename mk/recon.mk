# mk/recon.mk - Hartley reproduction tool (tools/hartley_tables).
#
#   make tables              build and run: Tables 1 and 2 (50 scenes per
#                            noise level) and the Oxford house
#   make tables RUNS=10      fewer scenes
#                            (also writes the plot build/tables.svg)
#   make bench               includes the tables
#
# The tool links libmvg.a and libmvgio.a of the current variant.

RUNS ?= 50
HARTLEY_TABLES := $(BUILD)/tools/hartley_tables

$(HARTLEY_TABLES): tools/hartley_tables.c $(LIB) $(IOLIB) $(wildcard include/mvg/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(OPT) -Wall -Wextra $(SANFLAGS) $(CPPFLAGS) $< $(IOLIB) $(LIB) -o $@ -lm

.PHONY: tables
tables: $(HARTLEY_TABLES)
	$(HARTLEY_TABLES) --runs $(RUNS) --data $(MVG_DATA) --svg build/tables.svg

bench:: tables
