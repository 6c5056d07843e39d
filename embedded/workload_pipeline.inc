/* embedded/workload_pipeline.inc - the workload when the pipeline exists:
 * mvg_reconstruct_uncalibrated (Hartley §10, stages 1-6) with default
 * options (or the small-RAM ones, emb_small_ram); the progress callback (called at the start of each stage)
 * marks the stages.  Included by workload.c. */
static mvg_real emb_R[9 * EMB_MAX_VIEWS], emb_t[3 * EMB_MAX_VIEWS];
static mvg_real emb_X[3 * EMB_MAX_POINTS], emb_view_rms[EMB_MAX_VIEWS];
static unsigned char emb_view_ok[EMB_MAX_VIEWS], emb_point_ok[EMB_MAX_POINTS];
static mvg_reconstruct_report emb_rep;
static mvg_real emb_K[9];
static int emb_have_K;

int emb_workload_K(mvg_real K[9])
{
    if (emb_have_K) memcpy(K, emb_K, sizeof emb_K);
    return emb_have_K;
}

static const char *const emb_stage_names[] = {
    "input checks", "1 projective reconstruction (§6)", "2 quasi-affine, cheiral LP (§9)",
    "3 K from the plane at infinity (§8)", "4 search for a positive-definite C (§9)",
    "5 projective to Euclidean LM (§7)", "6 Euclidean bundle adjustment (§5)",
};

static int emb_progress(void *user, int stage)
{
    (void)user;
    emb_stage(stage >= 0 && stage <= 6 ? emb_stage_names[stage] : "stage ?");
    return 0;
}

static void emb_options(mvg_reconstruct_options *o)
{
    mvg_reconstruct_options_default(o);
    if (emb_small_ram) {
        o->proj.solver = MVG_BA_CG;
        o->ebundle.solver = MVG_BA_CG;
    }
}

size_t emb_workload_workspace(const mvg_tracks *t)
{
    mvg_reconstruct_options o;
    emb_options(&o);
    return mvg_reconstruct_uncalibrated_workspace(t, &o);
}

mvg_status emb_workload_run(const mvg_tracks *t, mvg_arena *a, double *quality)
{
    mvg_reconstruct_options o;
    mvg_reconstruct_result res;
    mvg_status st;
    if (t->n_views > EMB_MAX_VIEWS || t->n_tracks > EMB_MAX_POINTS) return MVG_EINVAL;
    emb_options(&o);
    o.progress = emb_progress;
    memset(&res, 0, sizeof res);
    res.R = emb_R;
    res.t = emb_t;
    res.X = emb_X;
    res.view_ok = emb_view_ok;
    res.point_ok = emb_point_ok;
    res.view_rms = emb_view_rms;
    emb_stage(emb_stage_names[0]);
    st = mvg_reconstruct_uncalibrated(t, &o, &res, &emb_rep, a);
    emb_stage(NULL);
    emb_have_K = st == MVG_OK;
    if (emb_have_K) memcpy(emb_K, res.K, sizeof emb_K);
    if (quality) *quality = st == MVG_OK ? (double)res.rms : -1.0;
    return st;
}
