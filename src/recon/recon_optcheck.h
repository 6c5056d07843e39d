/* src/recon/recon_optcheck.h - every option of every stage checked at the
 * entry of the drivers, before any work (issue 19 item 4; private). */
#ifndef MVG_RECON_OPTCHECK_H
#define MVG_RECON_OPTCHECK_H
#include "mvg/recon.h"
#include "mvg/kanatani.h"

/* MVG_OK or MVG_EINVAL: the options of stage 4 (those mvg_recon_search
 * refuses, checked before stage 1 runs) and of its stage-5 LM. */
mvg_status mvg__recon_search_options_check(const mvg_recon_search_options *o);

/* MVG_OK or MVG_EINVAL: the options of mvg_reconstruct_options that no
 * stage's own workspace query already refuses: flags (unknown bits),
 * n_final (>= 1), search.  (proj and ebundle: their workspace queries
 * return 0, which the drivers turn into MVG_EINVAL.) */
mvg_status mvg__recon_options_check(const mvg_reconstruct_options *o);

/* MVG_OK or MVG_EINVAL: likewise for mvg_kanatani_options on the tracks t
 * (fact.ref_view must name one of its views): projective, fact, daq (f0,
 * u0, v0 only when daq_auto_init is 0: otherwise they are set from the
 * tracks), p2e, search, flags. */
mvg_status mvg__kan_options_check(const mvg_tracks *t, const mvg_kanatani_options *o);
#endif
