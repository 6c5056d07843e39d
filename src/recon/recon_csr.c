/* src/recon/recon_csr.c - the observations grouped by view or by track
 * (CSR) for the recon stages (recon_internal.h). */
#include "recon_internal.h"

void mvg__recon_csr(int n, int no, const mvg_obs *obs, int by_view, int *ptr, int *idx)
{
    mvg__recon_csr_sel(n, no, obs, by_view, NULL, ptr, idx);
}

void mvg__recon_csr_sel(int n, int no, const mvg_obs *obs, int by_view, const unsigned char *sel,
                        int *ptr, int *idx)
{
    int k, j;
    for (j = 0; j <= n; j++) ptr[j] = 0;
    for (k = 0; k < no; k++)
        if (!sel || sel[k]) ptr[(by_view ? obs[k].view : obs[k].track) + 1]++;
    for (j = 0; j < n; j++) ptr[j + 1] += ptr[j];
    for (k = 0; k < no; k++)
        if (!sel || sel[k]) idx[ptr[by_view ? obs[k].view : obs[k].track]++] = k;
    for (j = n; j > 0; j--) ptr[j] = ptr[j - 1];
    ptr[0] = 0;
}

void mvg__recon_by_track(const mvg_tracks *t, int *tptr, int *tobs)
{
    mvg__recon_csr(t->n_tracks, t->n_obs, t->obs, 0, tptr, tobs);
}
