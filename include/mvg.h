/* mvg.h - the whole library (core, linalg, opt, geom, recon): include this
 * or the individual mvg/ headers.  The file layer (native only, libmvgio.a)
 * has its own headers: mvg/tracks_io.h, mvg/model_io.h, mvg/bal_io.h,
 * mvg/mps.h, mvg/nist.h. */
#ifndef MVG_H
#define MVG_H
#include "mvg/core.h"
#include "mvg/blas.h"
#include "mvg/lu.h"
#include "mvg/qr.h"
#include "mvg/chol.h"
#include "mvg/eig.h"
#include "mvg/svd.h"
#include "mvg/mat3.h"
#include "mvg/affine.h"
#include "mvg/ba.h"
#include "mvg/camera.h"
#include "mvg/daq.h"
#include "mvg/fundamental.h"
#include "mvg/homography.h"
#include "mvg/horn.h"
#include "mvg/kanatani.h"
#include "mvg/lm.h"
#include "mvg/lp.h"
#include "mvg/lp_margin.h"
#include "mvg/normalize.h"
#include "mvg/projfact.h"
#include "mvg/recon.h"
#include "mvg/refine.h"
#include "mvg/resection.h"
#include "mvg/rotation.h"
#include "mvg/synth.h"
#include "mvg/tensor.h"
#include "mvg/tracks.h"
#include "mvg/triangulate.h"
#endif
