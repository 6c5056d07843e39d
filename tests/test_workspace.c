/* tests/test_workspace.c - the canary test of every routine whose size
 * query runs its allocation plan on a measuring arena (core.h's rule), from
 * one table: for each entry
 *   - the query is valid (not 0, not SIZE_MAX);
 *   - an aligned arena of exactly the query's bytes works, the canaries
 *     around it are intact and the arena is given back;
 *   - one byte short gives MVG_ENOMEM, every output (filled with a
 *     sentinel, in/out arguments with their input) untouched, the arena
 *     given back;
 *   - an arena with a block already taken (mark > 0) is given back to that
 *     mark, and a buffer 1 byte past an aligned address works with the
 *     query + MVG_ALIGN - 1 bytes.
 * (mvg_chol_packed_factor's canary is in test_ba_chol.c: its input is
 * larger than the out buffer.)
 * An entry's run function calls the routine on fixed inputs (built once,
 * in setup) and writes every output into the out buffer it is handed. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include "testutil.h"
#include "support/geomtest.h"
#include "recon_scene.h"
#include "mvg/chol.h"
#include "mvg/lu.h"
#include "mvg/eig.h"
#include "mvg/qr.h"
#include "mvg/svd.h"
#include "mvg/fundamental.h"
#include "mvg/resection.h"
#include "mvg/triangulate.h"
#include "mvg/lp.h"
#include "mvg/lp_margin.h"
#include "mvg/lm.h"
#include "mvg/daq.h"
#include "mvg/projfact.h"
#include "mvg/affine.h"
#include "mvg/tracks.h"
#include "mvg/homography.h"
#include "mvg/kanatani.h"

/* ------------------------------------------------------------ fixtures */

#define GV 6                 /* views of the geometry scene */
#define GP 40                /* its points                  */
#define OUT_BYTES 32768
#define SENTINEL 0x5A

static struct {
    mvg_real A[64], B[64], S6[36];                 /* dense matrices */
    mvg_real P[12 * GV], X[3 * GP], x[2 * GV * GP], K[9 * GV];
    mvg_real xv[2 * GV];                           /* point 0 in every view */
    rs_scene rs;                                   /* projective scene */
    mvg_real uv[GP * 2 * GV];                      /* orthographic tracks */
    mvg_real lpA[6];
    mvg_real hx2[2 * GP];                          /* view 0's points by a homography */
} F;

/* The out buffer: outputs and in/out arguments of one run. */
static union {
    unsigned char b[OUT_BYTES];
    mvg_real r[OUT_BYTES / sizeof(mvg_real)];
} O, SNAP;

static void make_fixtures(void)
{
    mvg_rng r;
    mvg_synth_options so;
    mvg_real R[9 * GV], t[3 * GV];
    int i, j, k, v;
    mvg_rng_seed(&r, 2026);
    tu_rand_mat(&r, 8, 8, F.A, 8);
    tu_rand_mat(&r, 8, 8, F.B, 8);
    for (i = 0; i < 6; i++)                  /* S6 = A A^T + 6 I: SPD */
        for (j = 0; j < 6; j++) {
            mvg_real s = i == j ? 6 : 0;
            for (k = 0; k < 6; k++) s += F.A[8 * i + k] * F.A[8 * j + k];
            F.S6[6 * i + j] = s;
        }
    tu_scene(&r, GV, GP, MVG_R(6.0), MVG_R(0.3), F.P, F.X, F.x, F.K, R, t);
    for (v = 0; v < GV; v++) {
        F.xv[2 * v] = F.x[(size_t)v * GP * 2];
        F.xv[2 * v + 1] = F.x[(size_t)v * GP * 2 + 1];
    }
    mvg_synth_options_table2(&so);
    so.n_views = 8;
    so.n_points = 30;
    rs_make(&F.rs, &so, 7, MVG_R(1e-3));
    for (j = 0; j < GP; j++)                 /* orthographic: (R_v X)_{0,1} */
        for (v = 0; v < GV; v++)
            for (k = 0; k < 2; k++) {
                const mvg_real *Rv = R + 9 * v + 3 * k;
                F.uv[(size_t)j * 2 * GV + 2 * v + k] =
                    Rv[0] * F.X[3 * j] + Rv[1] * F.X[3 * j + 1] + Rv[2] * F.X[3 * j + 2];
            }
    for (j = 0; j < GP; j++) {               /* x2 ~ H x1, H = [1 .1 5; -.2 .9 3; 1e-4 0 1] */
        const mvg_real *p = F.x + 2 * j;
        mvg_real w = MVG_R(1e-4) * p[0] + 1;
        F.hx2[2 * j] = (p[0] + MVG_R(0.1) * p[1] + 5) / w;
        F.hx2[2 * j + 1] = (MVG_R(-0.2) * p[0] + MVG_R(0.9) * p[1] + 3) / w;
    }
    for (i = 0; i < 6; i++) F.lpA[i] = (mvg_real)(i == 0 ? 1 : i == 3 ? 2 : i == 4 ? 3 :
                                                  i == 5 ? 2 : 0);
}

/* ------------------------------------------------------------ entries */

typedef struct ws_entry {
    const char *name;
    size_t (*query)(void);
    void (*prep)(void);                     /* in/out arguments into O; may be NULL */
    mvg_status (*run)(mvg_arena *ws);
} ws_entry;

#define OUTR(off) (O.r + (off))              /* mvg_real outputs at an offset */

/* linalg */
static size_t q_chol(void) { return mvg_chol_workspace(6); }
static void p_chol(void) { memcpy(OUTR(0), F.B, 12 * sizeof(mvg_real)); }
static mvg_status r_chol(mvg_arena *ws) { return mvg_chol_solve(6, 2, F.S6, 6, OUTR(0), 2, ws); }
static size_t q_lu(void) { return mvg_lu_workspace(6); }
static mvg_status r_lu_solve(mvg_arena *ws) { return mvg_lu_solve(6, 2, F.S6, 6, OUTR(0), 2, ws); }
static mvg_status r_lu_inv(mvg_arena *ws) { return mvg_lu_inverse(6, F.A, 8, OUTR(0), 6, ws); }
static mvg_status r_lu_det(mvg_arena *ws) { return mvg_lu_det(6, F.A, 8, OUTR(0), ws); }
static size_t q_eig(void) { return mvg_eig_workspace(6); }
static mvg_status r_eig(mvg_arena *ws)
{
    return mvg_eig_jacobi(6, F.S6, 6, OUTR(0), OUTR(8), 6, (int *)(void *)OUTR(60), ws);
}
static size_t q_qr(void) { return mvg_qr_workspace(7, 4); }
static mvg_status r_qr(mvg_arena *ws) { return mvg_qr(7, 4, F.A, 8, OUTR(0), 4, OUTR(32), 4, ws); }
static size_t q_lstsq(void) { return mvg_qr_lstsq_workspace(7, 4, 2); }
static mvg_status r_lstsq(mvg_arena *ws)
{
    return mvg_qr_lstsq(7, 4, 2, F.A, 8, F.B, 8, OUTR(0), 2, OUTR(10), ws);
}
static size_t q_rq(void) { return mvg_rq_workspace(5); }
static mvg_status r_rq(mvg_arena *ws) { return mvg_rq(5, F.A, 8, OUTR(0), 5, OUTR(32), 5, ws); }
static size_t q_rq3(void) { return mvg_rq3_workspace(); }
static mvg_status r_rq3(mvg_arena *ws) { return mvg_rq3(F.A, 8, OUTR(0), 3, OUTR(9), 3, ws); }
static size_t q_svd_tall(void) { return mvg_svd_workspace(7, 4, 0); }
static mvg_status r_svd_tall(mvg_arena *ws)
{
    return mvg_svd(7, 4, F.A, 8, OUTR(0), OUTR(8), 4, OUTR(40), 4, 0, ws);
}
static size_t q_svd_wide(void) { return mvg_svd_workspace(4, 7, MVG_SVD_FULL_U); }
static mvg_status r_svd_wide(mvg_arena *ws)
{
    return mvg_svd(4, 7, F.A, 8, OUTR(0), OUTR(8), 4, OUTR(40), 4, MVG_SVD_FULL_U, ws);
}
static size_t q_null_tall(void) { return mvg_null_vector_workspace(8, 6); }
static mvg_status r_null_tall(mvg_arena *ws)
{
    return mvg_null_vector(8, 6, F.A, 8, OUTR(0), OUTR(8), OUTR(9), ws);
}
static size_t q_null_wide(void) { return mvg_null_vector_workspace(5, 6); }
static mvg_status r_null_wide(mvg_arena *ws)
{
    return mvg_null_vector(5, 6, F.A, 8, OUTR(0), OUTR(8), OUTR(9), ws);
}

/* geom: views 0 and 1 of the scene */
#define X1 (F.x)
#define X2 (F.x + 2 * GP)
static size_t q_f8(void) { return mvg_fundamental_8pt_workspace(GP); }
static mvg_status r_f8(mvg_arena *ws) { return mvg_fundamental_8pt(GP, X1, 2, X2, 2, OUTR(0), ws); }
static size_t q_f8min(void) { return mvg_fundamental_8pt_workspace(8); }
static mvg_status r_f8min(mvg_arena *ws) { return mvg_fundamental_8pt(8, X1, 2, X2, 2, OUTR(0), ws); }
static size_t q_f7(void) { return mvg_fundamental_7pt_workspace(); }
static mvg_status r_f7(mvg_arena *ws)
{
    return mvg_fundamental_7pt(X1, 2, X2, 2, OUTR(0), (int *)(void *)OUTR(30), ws);
}
static size_t q_ransac(void) { return mvg_fundamental_ransac_workspace(GP); }
static mvg_status r_ransac(mvg_arena *ws)
{
    return mvg_fundamental_ransac(GP, X1, 2, X2, 2, NULL, OUTR(0), O.b + 100 * sizeof(mvg_real),
                                  (mvg_ransac_report *)(void *)OUTR(200), ws);
}
static size_t q_dlt(void) { return mvg_resection_dlt_workspace(GP); }
static mvg_status r_dlt(mvg_arena *ws) { return mvg_resection_dlt(GP, F.X, 3, X2, 2, OUTR(0), ws); }
static size_t q_rref(void) { return mvg_resection_refine_workspace(); }
static void p_rref(void) { memcpy(OUTR(0), F.P + 12, 12 * sizeof(mvg_real)); }
static mvg_status r_rref(mvg_arena *ws)
{
    return mvg_resection_refine(GP, F.X, 3, X2, 2, OUTR(0), NULL,
                                (mvg_refine_report *)(void *)OUTR(16), ws);
}
static size_t q_tri(void) { return mvg_triangulate_dlt_workspace(GV); }
static mvg_status r_tri(mvg_arena *ws)
{
    return mvg_triangulate_dlt(GV, F.P, F.xv, 2, NULL, OUTR(0), ws);
}

static size_t q_hdlt(void) { return mvg_homography_dlt_workspace(GP); }
static mvg_status r_hdlt(mvg_arena *ws)
{
    return mvg_homography_dlt(GP, X1, 2, F.hx2, 2, OUTR(0), ws);
}
static size_t q_hran(void) { return mvg_homography_ransac_workspace(GP); }
static mvg_status r_hran(mvg_arena *ws)
{
    return mvg_homography_ransac(GP, X1, 2, F.hx2, 2, NULL, OUTR(0), O.b + 100 * sizeof(mvg_real),
                                 (mvg_ransac_report *)(void *)OUTR(200), ws);
}
static size_t q_pdeg(void) { return mvg_pair_degeneracy_workspace(GP); }
static mvg_status r_pdeg(mvg_arena *ws)
{
    return mvg_pair_degeneracy(GP, X1, 2, X2, 2, NULL, O.b, O.b + GP,
                               (mvg_pair_degeneracy_report *)(void *)OUTR(100), ws);
}

/* opt */
static const mvg_real lp_c[2] = {3, 5}, lp_up[3] = {4, 12, 18};
static const mvg_real lp_lo[3] = {-MVG_LP_INF, -MVG_LP_INF, -MVG_LP_INF};
static size_t q_lp(void) { return mvg_lp_workspace(3, 2); }
static mvg_status r_lp(mvg_arena *ws)
{
    mvg_lp_problem p;
    memset(&p, 0, sizeof p);
    p.rows = 3; p.cols = 2; p.A = F.lpA; p.lda = 2; p.c = lp_c;
    p.row_lo = lp_lo; p.row_up = lp_up; p.maximize = 1;
    return mvg_lp_solve(&p, NULL, OUTR(0), OUTR(4), OUTR(8), (mvg_lp_report *)(void *)OUTR(16),
                        ws);
}
static size_t q_lpm(void) { return mvg_lp_margin_workspace(GP, 3); }
static mvg_status r_lpm(mvg_arena *ws)
{
    /* points in the half-space x_0 > 0.1 around (1, 0, 0): a positive margin */
    static mvg_real A[3 * GP];
    int j;
    for (j = 0; j < GP; j++) {
        A[3 * j] = MVG_R(1.0) + MVG_R(0.1) * F.X[3 * j];
        A[3 * j + 1] = F.X[3 * j + 1];
        A[3 * j + 2] = F.X[3 * j + 2];
    }
    return mvg_lp_margin(GP, 3, A, 3, NULL, OUTR(0), OUTR(4),
                         (mvg_lp_margin_report *)(void *)OUTR(8), ws);
}
/* Rosenbrock as residuals (10 (x1 - x0^2), 1 - x0), with its Jacobian */
static int rb_f(void *u, const mvg_real *x, mvg_real *f)
{
    (void)u;
    f[0] = 10 * (x[1] - x[0] * x[0]);
    f[1] = 1 - x[0];
    f[2] = MVG_R(0.5) * (x[0] + x[1]);
    return 0;
}
static int rb_j(void *u, const mvg_real *x, mvg_real *J)
{
    (void)u;
    J[0] = -20 * x[0]; J[1] = 10;
    J[2] = -1; J[3] = 0;
    J[4] = MVG_R(0.5); J[5] = MVG_R(0.5);
    return 0;
}
static mvg_lm_problem lm_problem(void)
{
    mvg_lm_problem p;
    memset(&p, 0, sizeof p);
    p.n_params = 2;
    p.n_resid = 3;
    p.func = rb_f;
    p.jac = rb_j;
    return p;
}
static const mvg_real lm_x0[2] = {MVG_R(-1.2), 1};
static size_t q_lm(void) { mvg_lm_problem p = lm_problem(); return mvg_lm_workspace(&p); }
static void p_lm(void) { memcpy(OUTR(0), lm_x0, sizeof lm_x0); }
static mvg_status r_lm(mvg_arena *ws)
{
    mvg_lm_problem p = lm_problem();
    return mvg_lm_solve(&p, NULL, OUTR(0), (mvg_lm_report *)(void *)OUTR(4), ws);
}
static size_t q_lmcov(void) { mvg_lm_problem p = lm_problem(); return mvg_lm_covariance_workspace(&p); }
static mvg_status r_lmcov(mvg_arena *ws)
{
    mvg_lm_problem p = lm_problem();
    return mvg_lm_covariance(&p, NULL, lm_x0, MVG_LM_COV_UNSCALED, OUTR(0), 2, OUTR(4), ws);
}
static size_t q_lmchk(void)
{
    mvg_lm_problem p = lm_problem();
    return mvg_lm_check_jacobian_workspace(&p);
}
static mvg_status r_lmchk(mvg_arena *ws)
{
    mvg_lm_problem p = lm_problem();
    return mvg_lm_check_jacobian(&p, lm_x0, OUTR(0), (int *)(void *)OUTR(2),
                                 (int *)(void *)OUTR(3), ws);
}

/* recon: the projective scene */
#define RS (F.rs)
static size_t q_kinf(void) { return mvg_recon_k_from_plane_workspace(RS.n); }
static mvg_status r_kinf(mvg_arena *ws)
{
    return mvg_recon_k_from_plane(&RS.pr, RS.v, OUTR(0),
                                  (mvg_recon_kinf_info *)(void *)OUTR(16), ws);
}
static size_t q_vp(void) { return mvg_recon_affine_workspace(); }
static mvg_status r_vp(mvg_arena *ws)
{
    return mvg_recon_vanishing_parallel(RS.Xh, RS.Xh + 4, RS.Xh + 8, RS.Xh + 12, OUTR(0), ws);
}
static size_t q_pfp(void) { return mvg_recon_plane_from_points_workspace(5); }
static mvg_status r_pfp(mvg_arena *ws)
{
    return mvg_recon_plane_from_points(5, RS.Xh, OUTR(0), ws);
}
/* quasi-affine changes the signs of pr's cameras and points: it runs on a
 * copy in O */
static mvg_projective qa_pr(void)
{
    mvg_projective pr = RS.pr;
    pr.P = OUTR(0);
    pr.X = OUTR(12 * RS_MAXV);
    return pr;
}
static size_t q_qa(void) { return mvg_recon_quasi_affine_workspace(RS.n, RS.m, RS.tracks.n_obs); }
static void p_qa(void)
{
    memcpy(OUTR(0), RS.P, 12 * (size_t)RS.n * sizeof(mvg_real));
    memcpy(OUTR(12 * RS_MAXV), RS.Xh, 4 * (size_t)RS.m * sizeof(mvg_real));
}
static mvg_status r_qa(mvg_arena *ws)
{
    mvg_projective pr = qa_pr();
    return mvg_recon_quasi_affine(&RS.tracks, &pr, OUTR(16 * RS_MAXV + 4 * RS_MAXP),
                                  (mvg_recon_cheiral_report *)(void *)
                                      OUTR(16 * RS_MAXV + 4 * RS_MAXP + 4), ws);
}
static void p_kv(void)                     /* K and v near the truth (in/out) */
{
    int k;
    memcpy(OUTR(0), RS.K, 9 * sizeof(mvg_real));
    OUTR(0)[0] *= MVG_R(1.02);
    OUTR(0)[4] *= MVG_R(0.99);
    for (k = 0; k < 3; k++) OUTR(9)[k] = RS.v[k] * MVG_R(1.01);
}
static size_t q_p2e(void) { return mvg_recon_p2e_workspace(RS.n); }
static mvg_status r_p2e(mvg_arena *ws)
{
    return mvg_recon_p2e(&RS.pr, NULL, OUTR(0), OUTR(9), (mvg_recon_p2e_report *)(void *)OUTR(16),
                         ws);
}
static size_t q_search(void) { return mvg_recon_search_workspace(RS.n, RS.m); }
static mvg_status r_search(mvg_arena *ws)
{
    mvg_recon_search_options so;
    mvg_recon_search_options_default(&so);
    so.n_candidates = 2;
    so.max_tries = 4;
    return mvg_recon_search(&RS.tracks, &RS.pr, RS.v, &so, OUTR(0), OUTR(9),
                            (mvg_recon_search_report *)(void *)OUTR(16), ws);
}
static mvg_euclidean eu_out(void)
{
    mvg_euclidean e;
    memset(&e, 0, sizeof e);
    e.n_views = RS.n;
    e.n_points = RS.m;
    e.R = OUTR(0);
    e.t = OUTR(9 * RS_MAXV);
    e.X = OUTR(12 * RS_MAXV);
    return e;
}
static size_t q_up(void) { return mvg_recon_upgrade_workspace(); }
static mvg_status r_up(mvg_arena *ws)
{
    mvg_euclidean e = eu_out();
    mvg_status st = mvg_recon_upgrade(&RS.tracks, &RS.pr, RS.K, RS.v, &e, ws);
    if (st == MVG_OK) memcpy(OUTR(12 * RS_MAXV + 3 * RS_MAXP), e.K, sizeof e.K);
    return st;
}
/* the Euclidean bundle from the truth (in/out: K, R, t, X) */
static void p_eb(void)
{
    memcpy(OUTR(0), RS.R, 9 * (size_t)RS.n * sizeof(mvg_real));
    memcpy(OUTR(9 * RS_MAXV), RS.t, 3 * (size_t)RS.n * sizeof(mvg_real));
    memcpy(OUTR(12 * RS_MAXV), RS.X, 3 * (size_t)RS.m * sizeof(mvg_real));
    memcpy(OUTR(12 * RS_MAXV + 3 * RS_MAXP), RS.K, 9 * sizeof(mvg_real));
}
static mvg_recon_ebundle_options eb_options(int covariance)
{
    mvg_recon_ebundle_options o;
    mvg_recon_ebundle_options_default(&o);
    o.covariance = covariance;
    return o;
}
static mvg_status eb_run(mvg_arena *ws, int covariance)
{
    mvg_recon_ebundle_options o = eb_options(covariance);
    mvg_euclidean e = eu_out();
    mvg_status st;
    memcpy(e.K, OUTR(12 * RS_MAXV + 3 * RS_MAXP), sizeof e.K);
    st = mvg_recon_euclidean_ba(&RS.tracks, &o, &e,
                                (mvg_recon_ebundle_report *)(void *)
                                    OUTR(12 * RS_MAXV + 3 * RS_MAXP + 9), ws);
    if (st == MVG_OK) memcpy(OUTR(12 * RS_MAXV + 3 * RS_MAXP), e.K, sizeof e.K);
    return st;
}
static size_t q_eb(void)
{
    mvg_recon_ebundle_options o = eb_options(0);
    return mvg_recon_euclidean_ba_workspace(&RS.tracks, &o);
}
static mvg_status r_eb(mvg_arena *ws) { return eb_run(ws, 0); }
static size_t q_ebcov(void)
{
    mvg_recon_ebundle_options o = eb_options(1);
    return mvg_recon_euclidean_ba_workspace(&RS.tracks, &o);
}
static mvg_status r_ebcov(mvg_arena *ws) { return eb_run(ws, 1); }
static mvg_daq_result daq_out(void)
{
    mvg_daq_result d;
    memset(&d, 0, sizeof d);
    d.n_views = RS.n;
    d.n_points = RS.m;
    d.K = OUTR(0);
    d.R = OUTR(9 * RS_MAXV);
    d.t = OUTR(18 * RS_MAXV);
    d.X = OUTR(21 * RS_MAXV);
    d.view_ok = (unsigned char *)(void *)OUTR(21 * RS_MAXV + 3 * RS_MAXP);
    d.point_ok = d.view_ok + RS_MAXV;
    return d;
}
static size_t q_daq(void) { return mvg_daq_workspace(RS.n, RS.m); }
static mvg_status r_daq(mvg_arena *ws)
{
    mvg_daq_result d = daq_out();
    mvg_status st = mvg_daq_upgrade(&RS.pr, &RS.tracks, NULL, &d,
                                    (mvg_daq_report *)(void *)OUTR(2048), ws);
    if (st == MVG_OK) memcpy(OUTR(2000), d.H, sizeof d.H);
    return st;
}
static size_t q_daqm(void) { return mvg_daq_motion_workspace(RS.n, RS.m); }
static mvg_status r_daqm(mvg_arena *ws)
{
    mvg_real H[16];
    mvg_daq_result d = daq_out();
    mvg_status st;
    int i, j;
    /* H = [K^-1 0; v^T 1]^-1 = [K 0; -v^T K 1] takes the projective frame of
     * rs_make to the Euclidean one */
    memset(H, 0, sizeof H);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            H[4 * i + j] = RS.K[3 * i + j];
            H[12 + j] -= RS.v[i] * RS.K[3 * i + j];
        }
    H[15] = 1;
    st = mvg_daq_motion(&RS.pr, &RS.tracks, H, RS.K, 0, &d, (int *)(void *)OUTR(2000), ws);
    if (st == MVG_OK) memcpy(OUTR(2001), d.H, sizeof d.H);
    return st;
}
static mvg_projective pf_out(void)
{
    mvg_projective p;
    memset(&p, 0, sizeof p);
    p.n_views = RS.n;
    p.n_points = RS.m;
    p.P = OUTR(0);
    p.X = OUTR(12 * RS_MAXV);
    p.view_ok = (unsigned char *)(void *)OUTR(12 * RS_MAXV + 4 * RS_MAXP);
    p.point_ok = p.view_ok + RS_MAXV;
    return p;
}
static size_t q_pf(void) { return mvg_projfact_tracks_workspace(&RS.tracks, MVG_PROJFACT_PRIMAL); }
static mvg_status r_pf(mvg_arena *ws)
{
    mvg_projective p = pf_out();
    mvg_projfact_options o;
    mvg_status st;
    mvg_projfact_options_default(&o);
    o.max_iter = 5;
    st = mvg_projfact(&RS.tracks, &o, &p, NULL, ws);  /* (its history is caller-owned) */
    if (st == MVG_OK) memcpy(OUTR(2999), &p.ref_view, sizeof p.ref_view);
    return st == MVG_ENOCONV ? MVG_OK : st;
}
static size_t q_pfd(void) { return mvg_projfact_workspace(RS.n, RS.m, MVG_PROJFACT_DUAL); }
static mvg_status r_pfd(mvg_arena *ws)
{
    /* the dense xy of the tracks, in the order of mvg_projfact */
    static mvg_real xy[RS_MAXV * 2 * RS_MAXP];
    mvg_projective p = pf_out();
    mvg_projfact_options o;
    mvg_status st;
    int k;
    for (k = 0; k < RS.tracks.n_obs; k++) {
        const mvg_obs *ob = RS.tracks.obs + k;
        xy[(size_t)ob->view * 2 * RS.m + 2 * ob->track] = ob->x;
        xy[(size_t)ob->view * 2 * RS.m + 2 * ob->track + 1] = ob->y;
    }
    mvg_projfact_options_default(&o);
    o.method = MVG_PROJFACT_DUAL;
    o.max_iter = 5;
    st = mvg_projfact_raw(RS.n, RS.m, xy, 2 * RS.m, &o, &p,
                          NULL, ws);
    if (st == MVG_OK) memcpy(OUTR(2999), &p.ref_view, sizeof p.ref_view);
    return st == MVG_ENOCONV ? MVG_OK : st;
}
/* stage 1, robust (the default) and plain (every observation trusted) */
static mvg_recon_projective_options proj_options(int robust)
{
    mvg_recon_projective_options o;
    mvg_recon_projective_options_default(&o);
    o.robust = robust;
    return o;
}
static size_t q_proj_in(int robust)
{
    mvg_recon_projective_options o = proj_options(robust);
    return mvg_recon_projective_workspace(&RS.tracks, &o);
}
static mvg_status r_proj_in(mvg_arena *ws, int robust)
{
    mvg_recon_projective_options o = proj_options(robust);
    mvg_projective p = pf_out();
    return mvg_recon_projective(&RS.tracks, &o, &p,
                                (unsigned char *)(void *)OUTR(2400),
                                (mvg_recon_projective_report *)(void *)OUTR(3000), ws);
}
static size_t q_proj(void) { return q_proj_in(1); }
static mvg_status r_proj(mvg_arena *ws) { return r_proj_in(ws, 1); }
static size_t q_projp(void) { return q_proj_in(0); }
static mvg_status r_projp(mvg_arena *ws) { return r_proj_in(ws, 0); }
/* the whole pipeline (Hartley's route, robust): outputs into O */
static size_t q_recon(void) { return mvg_reconstruct_workspace(&RS.tracks, NULL); }
static mvg_reconstruct_result recon_out(void)
{
    mvg_reconstruct_result res;
    memset(&res, 0, sizeof res);
    res.R = OUTR(0);
    res.t = OUTR(9 * RS_MAXV);
    res.X = OUTR(12 * RS_MAXV);
    res.view_ok = (unsigned char *)(void *)OUTR(12 * RS_MAXV + 3 * RS_MAXP);
    res.point_ok = res.view_ok + RS_MAXV;
    res.obs_inlier = (unsigned char *)(void *)OUTR(2400);
    return res;
}
/* Kanatani's route (robust, factorization), the same outputs */
static size_t q_kan(void) { return mvg_kanatani_reconstruct_workspace(&RS.tracks, NULL); }
static mvg_status r_kan(mvg_arena *ws)
{
    mvg_reconstruct_result res = recon_out();
    mvg_kanatani_report rep;
    mvg_status st = mvg_kanatani_reconstruct(&RS.tracks, NULL, &res, &rep, ws);
    if (st == MVG_OK) memcpy(OUTR(3000), res.K, sizeof res.K);
    return st;
}
static mvg_status r_recon(mvg_arena *ws)
{
    mvg_reconstruct_result res;
    mvg_reconstruct_report rep;
    mvg_status st;
    res = recon_out();
    st = mvg_reconstruct_uncalibrated(&RS.tracks, NULL, &res, &rep, ws);
    if (st == MVG_OK) memcpy(OUTR(3000), res.K, sizeof res.K);
    return st;
}
static size_t q_aff(void) { return mvg_affine_factorize_workspace(GV, GP); }
static mvg_status r_aff(mvg_arena *ws)
{
    return mvg_affine_factorize(GV, GP, F.uv, 2 * GV, MVG_AFFINE_ORTHOGRAPHIC, NULL, OUTR(0),
                                OUTR(9 * GV), OUTR(18 * GV), OUTR(21 * GV), OUTR(21 * GV + 3 * GP),
                                OUTR(21 * GV + 6 * GP),
                                (mvg_affine_report *)(void *)OUTR(29 * GV + 6 * GP), ws);
}
static size_t q_tv(void)
{
    return mvg_tracks_validate_workspace(RS.tracks.n_views, RS.tracks.n_tracks, RS.tracks.n_obs);
}
static mvg_status r_tv(mvg_arena *ws)
{
    return mvg_tracks_validate(&RS.tracks, (mvg_tracks_info *)(void *)OUTR(0), ws);
}

static const ws_entry table[] = {
    {"mvg_chol_solve", q_chol, p_chol, r_chol},
    {"mvg_lu_solve", q_lu, p_chol, r_lu_solve},
    {"mvg_lu_inverse", q_lu, NULL, r_lu_inv},
    {"mvg_lu_det", q_lu, NULL, r_lu_det},
    {"mvg_eig_jacobi", q_eig, NULL, r_eig},
    {"mvg_qr", q_qr, NULL, r_qr},
    {"mvg_qr_lstsq", q_lstsq, NULL, r_lstsq},
    {"mvg_rq", q_rq, NULL, r_rq},
    {"mvg_rq3", q_rq3, NULL, r_rq3},
    {"mvg_svd (tall, V)", q_svd_tall, NULL, r_svd_tall},
    {"mvg_svd (wide, full U)", q_svd_wide, NULL, r_svd_wide},
    {"mvg_null_vector (tall)", q_null_tall, NULL, r_null_tall},
    {"mvg_null_vector (wide)", q_null_wide, NULL, r_null_wide},
    {"mvg_fundamental_8pt", q_f8, NULL, r_f8},
    {"mvg_fundamental_8pt (n = 8)", q_f8min, NULL, r_f8min},
    {"mvg_fundamental_7pt", q_f7, NULL, r_f7},
    {"mvg_fundamental_ransac", q_ransac, NULL, r_ransac},
    {"mvg_resection_dlt", q_dlt, NULL, r_dlt},
    {"mvg_resection_refine", q_rref, p_rref, r_rref},
    {"mvg_triangulate_dlt", q_tri, NULL, r_tri},
    {"mvg_homography_dlt", q_hdlt, NULL, r_hdlt},
    {"mvg_homography_ransac", q_hran, NULL, r_hran},
    {"mvg_pair_degeneracy", q_pdeg, NULL, r_pdeg},
    {"mvg_lp_solve", q_lp, NULL, r_lp},
    {"mvg_lp_margin", q_lpm, NULL, r_lpm},
    {"mvg_lm_solve", q_lm, p_lm, r_lm},
    {"mvg_lm_covariance", q_lmcov, NULL, r_lmcov},
    {"mvg_lm_check_jacobian", q_lmchk, NULL, r_lmchk},
    {"mvg_recon_k_from_plane", q_kinf, NULL, r_kinf},
    {"mvg_recon_vanishing_parallel", q_vp, NULL, r_vp},
    {"mvg_recon_plane_from_points", q_pfp, NULL, r_pfp},
    {"mvg_recon_quasi_affine", q_qa, p_qa, r_qa},
    {"mvg_recon_p2e", q_p2e, p_kv, r_p2e},
    {"mvg_recon_search", q_search, NULL, r_search},
    {"mvg_recon_upgrade", q_up, NULL, r_up},
    {"mvg_recon_euclidean_ba", q_eb, p_eb, r_eb},
    {"mvg_recon_euclidean_ba (covariance)", q_ebcov, p_eb, r_ebcov},
    {"mvg_daq_upgrade", q_daq, NULL, r_daq},
    {"mvg_daq_motion", q_daqm, NULL, r_daqm},
    {"mvg_projfact", q_pf, NULL, r_pf},
    {"mvg_projfact_raw (dual)", q_pfd, NULL, r_pfd},
    {"mvg_recon_projective", q_proj, NULL, r_proj},
    {"mvg_recon_projective (plain)", q_projp, NULL, r_projp},
    {"mvg_reconstruct_uncalibrated", q_recon, NULL, r_recon},
    {"mvg_kanatani_reconstruct", q_kan, NULL, r_kan},
    {"mvg_affine_factorize", q_aff, NULL, r_aff},
    {"mvg_tracks_validate", q_tv, NULL, r_tv},
};

/* ------------------------------------------------------------ harness */

static void fill_out(const ws_entry *e)
{
    memset(O.b, SENTINEL, sizeof O.b);
    if (e->prep) e->prep();
    memcpy(SNAP.b, O.b, sizeof O.b);
}

/* index of the first byte of O that differs from the snapshot, or -1 */
static long out_changed(void)
{
    size_t i;
    for (i = 0; i < sizeof O.b; i++)
        if (O.b[i] != SNAP.b[i]) return (long)i;
    return -1;
}

static void check_entry(const ws_entry *e)
{
    size_t q = e->query(), pre = 64;
    tu_arena t;
    mvg_status st;
    unsigned char *raw;
    mvg_arena a;
    if (q == 0 || q == SIZE_MAX) {
        print_error("%s: query returned %zu\n", e->name, q);
        fail();
    }
    /* the exact size works and is given back */
    fill_out(e);
    tu_arena_open(&t, q);
    st = e->run(&t.a);
    if (st != MVG_OK) {
        print_error("%s: %s with the query's %zu bytes\n", e->name, mvg_status_name(st), q);
        fail();
    }
    tu_arena_close(&t, 0);
    /* one byte short: ENOMEM, outputs untouched, arena given back */
    fill_out(e);
    tu_arena_open(&t, q - 1);
    st = e->run(&t.a);
    if (st != MVG_ENOMEM) {
        print_error("%s: %s with %zu bytes (query %zu), expected MVG_ENOMEM\n", e->name,
                    mvg_status_name(st), q - 1, q);
        fail();
    }
    if (out_changed() >= 0) {
        print_error("%s: MVG_ENOMEM wrote output byte %ld\n", e->name, out_changed());
        fail();
    }
    tu_arena_close(&t, 0);
    /* something already in the arena: given back to that mark */
    fill_out(e);
    tu_arena_open(&t, q + pre);
    assert_non_null(mvg_arena_alloc(&t.a, pre));
    assert_ok(e->run(&t.a));
    assert_int_equal(mvg_arena_mark(&t.a), pre);
    mvg_arena_reset(&t.a, 0);
    tu_arena_close(&t, 0);
    /* a buffer 1 byte past an aligned address: q + MVG_ALIGN - 1 bytes */
    fill_out(e);
    raw = (unsigned char *)malloc(q + 2 * MVG_ALIGN);
    assert_non_null(raw);
    assert_ok(mvg_arena_init(&a, raw + (MVG_ALIGN + 1 - (uintptr_t)raw % MVG_ALIGN) % MVG_ALIGN,
                             q + MVG_ALIGN - 1));
    assert_int_equal((uintptr_t)a.base % MVG_ALIGN, 1);
    assert_ok(e->run(&a));
    assert_int_equal(mvg_arena_mark(&a), 0);
    free(raw);
}

static void test_table(void **state)
{
    size_t k;
    (void)state;
    for (k = 0; k < sizeof table / sizeof table[0]; k++) check_entry(&table[k]);
}

/* The rule of core.h on every query: 0 for invalid dimensions. */
static void test_invalid(void **state)
{
    (void)state;
    assert_int_equal(mvg_chol_workspace(-1), 0);
    assert_int_equal(mvg_lu_workspace(-1), 0);
    assert_int_equal(mvg_eig_workspace(-1), 0);
    assert_int_equal(mvg_qr_workspace(-1, 2), 0);
    assert_int_equal(mvg_qr_lstsq_workspace(3, 2, -1), 0);
    assert_int_equal(mvg_rq_workspace(-1), 0);
    assert_int_equal(mvg_svd_workspace(3, 3, 4), 0);
    assert_int_equal(mvg_null_vector_workspace(3, 0), 0);
    assert_int_equal(mvg_fundamental_8pt_workspace(-1), 0);
    assert_int_equal(mvg_fundamental_ransac_workspace(-1), 0);
    assert_int_equal(mvg_resection_dlt_workspace(-1), 0);
    assert_int_equal(mvg_triangulate_dlt_workspace(-1), 0);
    assert_int_equal(mvg_lp_workspace(-1, 2), 0);
    assert_int_equal(mvg_lp_margin_workspace(3, 0), 0);
    assert_int_equal(mvg_lm_workspace(NULL), 0);
    assert_int_equal(mvg_lm_covariance_workspace(NULL), 0);
    assert_int_equal(mvg_lm_check_jacobian_workspace(NULL), 0);
    assert_int_equal(mvg_recon_k_from_plane_workspace(0), 0);
    assert_int_equal(mvg_recon_plane_from_points_workspace(-1), 0);
    assert_int_equal(mvg_recon_quasi_affine_workspace(0, 3, 3), 0);
    assert_int_equal(mvg_recon_p2e_workspace(0), 0);
    assert_int_equal(mvg_recon_search_workspace(0, 3), 0);
    assert_int_equal(mvg_recon_euclidean_ba_workspace(NULL, NULL), 0);
    assert_int_equal(mvg_daq_workspace(0, 3), 0);
    assert_int_equal(mvg_daq_motion_workspace(3, -1), 0);
    assert_int_equal(mvg_projfact_workspace(1, 10, MVG_PROJFACT_PRIMAL), 0);
    assert_int_equal(mvg_projfact_tracks_workspace(NULL, MVG_PROJFACT_PRIMAL), 0);
    assert_int_equal(mvg_affine_factorize_workspace(0, 5), 0);
    assert_int_equal(mvg_tracks_validate_workspace(-1, 3, 3), 0);
    assert_int_equal(mvg_homography_dlt_workspace(-1), 0);
    assert_int_equal(mvg_homography_ransac_workspace(-1), 0);
    assert_int_equal(mvg_pair_degeneracy_workspace(-1), 0);
    assert_int_equal(mvg_chol_packed_workspace(-1), 0);
    assert_int_equal(mvg_chol_packed_workspace(10), 1);          /* takes nothing */
    /* overflow */
    assert_int_equal(mvg_svd_workspace(INT32_MAX, INT32_MAX, 0), SIZE_MAX);
}

static int setup(void **state)
{
    (void)state;
    make_fixtures();
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table),
        cmocka_unit_test(test_invalid),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
