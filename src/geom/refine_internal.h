/* src/geom/refine_internal.h - private helpers of the geom layer's
 * refinements (the small LM itself is public: mvg/refine.h). */
#ifndef MVG_REFINE_INTERNAL_H
#define MVG_REFINE_INTERNAL_H
#include "mvg/refine.h"

/* 1 if the options are valid. */
int mvg__refine_options_ok(const mvg_refine_options *o);

#endif
