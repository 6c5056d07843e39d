/* src/recon/recon_optcheck.c - the options of both routes checked at their
 * entry (issue 19 item 4: search.n_candidates = -1 ran stages 1-3 and gave
 * MVG_ENOTPD).  Each rule is the one the stage itself applies
 * (recon_cheiral.c, recon_p2e.c, kan_projfact.c, kan_daq.c); the stages
 * keep their own checks for direct calls. */
#include "recon_optcheck.h"

#define OC_FLAGS (MVG_RECON_ZERO_SKEW | MVG_RECON_SQUARE_PIXELS)

static int oc_finite(mvg_real x)
{
    return x == x && x - x == 0;
}

static mvg_status oc_p2e(const mvg_recon_p2e_options *o)
{
    return o->max_iter >= 1 && !(o->flags & ~OC_FLAGS) ? MVG_OK : MVG_EINVAL;
}

mvg_status mvg__recon_search_options_check(const mvg_recon_search_options *o)
{
    if (o->n_candidates < 1 || o->max_tries < 0 || o->n_sweep < 0 ||
        o->n_sweep > MVG_RECON_SEARCH_KEEP)
        return MVG_EINVAL;
    return oc_p2e(&o->p2e);
}

mvg_status mvg__recon_options_check(const mvg_reconstruct_options *o)
{
    /* Hartley's route also holds a principal point (stage 6; issue 21) */
    if ((o->flags & ~(OC_FLAGS | MVG_RECON_FIXED_PP)) || o->n_final < 1) return MVG_EINVAL;
    if (o->principal_point_set && (!oc_finite(o->principal_point[0]) || !oc_finite(o->principal_point[1])))
        return MVG_EINVAL;
    if (o->method != MVG_RECON_METHOD_HARTLEY && o->method != MVG_RECON_METHOD_FACTORIZATION)
        return MVG_EINVAL;
    return mvg__recon_search_options_check(&o->search);
}

mvg_status mvg__kan_options_check(const mvg_tracks *t, const mvg_kanatani_options *o)
{
    const mvg_projfact_options *f = &o->fact;
    const mvg_daq_options *d = &o->daq;
    if (o->projective != MVG_KAN_PROJ_FACTORIZATION && o->projective != MVG_KAN_PROJ_SEQUENTIAL)
        return MVG_EINVAL;
    if (o->flags & ~OC_FLAGS) return MVG_EINVAL;
    /* stage 1, factorization (kan_projfact.c) */
    if (f->method != MVG_PROJFACT_PRIMAL && f->method != MVG_PROJFACT_DUAL) return MVG_EINVAL;
    if (!(f->tol >= 0) || !oc_finite(f->tol) || f->max_iter < 0) return MVG_EINVAL;
    if (f->ref_view < -1 || (t && f->ref_view >= t->n_views)) return MVG_EINVAL;
    /* stage 2, the DAQ (kan_daq.c); f0, u0, v0 are replaced from the
     * tracks when daq_auto_init is set */
    if (!o->daq_auto_init &&
        (!(d->f0 > 0) || !(d->f0 <= MVG_REAL_MAX) || !oc_finite(d->u0) || !oc_finite(d->v0)))
        return MVG_EINVAL;
    if (!(d->tol >= 0) || !oc_finite(d->tol) || !(d->rel_tol >= 0) || !(d->rel_tol < 1) ||
        d->max_iter < 1)
        return MVG_EINVAL;
    /* the projective-to-Euclidean LM (its flags are set from flags) and the
     * fallback's search (its p2e.flags likewise) */
    if (o->p2e.max_iter < 1) return MVG_EINVAL;
    {
        mvg_recon_search_options so = o->search;
        so.p2e.flags = o->flags;
        return mvg__recon_search_options_check(&so);
    }
}
