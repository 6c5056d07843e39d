/* src/geom/refine_internal.h - private helpers of the geom layer's
 * refinements (their small LM is public: mvg_refine_lm_small in
 * mvg/refine.h over mvg_lm_small_solve in mvg/lm.h). */
#ifndef MVG_REFINE_INTERNAL_H
#define MVG_REFINE_INTERNAL_H
#include "mvg/refine.h"

/* 1 if the options are valid. */
int mvg__geom_refine_options_ok(const mvg_refine_options *o);

#endif
