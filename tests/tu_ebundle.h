/* tests/tu_ebundle.h - what the stage-6 bundle suites share
 * (test_ebundle_inplace.c, test_ebundle_sel.c): one bundle's outputs, the
 * byte-for-byte comparison of two of them, and the perturbed start on a
 * scene.
 *
 * Include after testutil.h and recon_scene.h (cmocka's asserts, rs_scene).
 */
#ifndef MVG_TU_EBUNDLE_H
#define MVG_TU_EBUNDLE_H
#include <string.h>
#include "mvg/core.h"

typedef struct eb_out {
    mvg_real R[9 * RS_MAXV], t[3 * RS_MAXV], X[3 * RS_MAXP];
    unsigned char vok[RS_MAXV], pok[RS_MAXP];
    mvg_euclidean e;
    mvg_recon_ebundle_report rep;
} eb_out;

/* the outputs of p and q are the same bytes */
static inline void tu_eb_same(const eb_out *p, const eb_out *q)
{
    assert_memory_equal(p->e.K, q->e.K, sizeof p->e.K);
    assert_memory_equal(p->R, q->R, sizeof p->R);
    assert_memory_equal(p->t, q->t, sizeof p->t);
    assert_memory_equal(p->X, q->X, sizeof p->X);
    assert_memory_equal(p->vok, q->vok, sizeof p->vok);
    assert_memory_equal(p->pok, q->pok, sizeof p->pok);
    assert_memory_equal(&p->rep, &q->rep, sizeof p->rep);
}

/* the start on scene S: the truth perturbed (K by a few %, t and X by 1%),
 * view 3 and points 5, 17 not estimated */
static inline void tu_eb_start(eb_out *p, const rs_scene *S)
{
    mvg_rng rng;
    int k;
    memset(p, 0, sizeof *p);
    p->e.n_views = S->n;
    p->e.n_points = S->m;
    p->e.R = p->R;
    p->e.t = p->t;
    p->e.X = p->X;
    p->e.view_ok = p->vok;
    p->e.point_ok = p->pok;
    memset(p->vok, 1, sizeof p->vok);
    memset(p->pok, 1, sizeof p->pok);
    p->vok[3] = 0;
    p->pok[5] = p->pok[17] = 0;
    memcpy(p->e.K, S->K, sizeof p->e.K);
    p->e.K[0] *= MVG_R(1.02); p->e.K[1] += 5; p->e.K[2] += 8; p->e.K[4] *= MVG_R(0.99); p->e.K[5] -= 6;
    memcpy(p->R, S->R, sizeof(mvg_real) * 9 * (size_t)S->n);
    memcpy(p->t, S->t, sizeof(mvg_real) * 3 * (size_t)S->n);
    memcpy(p->X, S->X, sizeof(mvg_real) * 3 * (size_t)S->m);
    mvg_rng_seed(&rng, 9);
    for (k = 3; k < 3 * S->n; k++) p->t[k] += MVG_R(0.01) * mvg_rng_gauss(&rng);
    for (k = 0; k < 3 * S->m; k++) p->X[k] += MVG_R(0.01) * mvg_rng_gauss(&rng);
}

/* noisy: S's observations with unit Gaussian noise (seed 5); inl: the
 * verdicts, every seventh observation (k % 7 == 3) rejected; gross != 0:
 * the rejected ones moved by gross pixels in x as well */
static inline void tu_eb_noisy(const rs_scene *S, mvg_obs *noisy, unsigned char *inl,
                               mvg_real gross)
{
    mvg_rng rng;
    int k;
    mvg_rng_seed(&rng, 5);
    for (k = 0; k < S->tracks.n_obs; k++) {
        noisy[k] = S->tracks.obs[k];
        noisy[k].x += mvg_rng_gauss(&rng);
        noisy[k].y += mvg_rng_gauss(&rng);
        inl[k] = (unsigned char)(k % 7 != 3);
        if (!inl[k] && gross != 0) noisy[k].x += gross;
    }
}

#endif
