# mk/p2esmall.mk - cond(J) of mvg_recon_p2e's Jacobian at the solution
# (why its normal equations are adequate); built only by `make bench`.
# Results: docs/bench/p2esmall.md.
#   make bench-p2e-cond

P2E_COND := $(BUILD)/tools/p2e_cond

$(P2E_COND): tools/p2e_cond.c src/recon/recon_p2e.c tests/recon_scene.h $(LIB) $(IOLIB) $(wildcard include/mvg/*.h) | cmocka
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) -O2 -Wall -Wextra $(SANFLAGS) $(CPPFLAGS) $< $(IOLIB) $(LIB) -o $@ -lcmocka -lm

.PHONY: bench-p2e-cond
bench-p2e-cond: $(P2E_COND)
	$(P2E_COND)
	$(P2E_COND) ../shared/data/oxford-house

bench:: bench-p2e-cond
