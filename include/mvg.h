/* mvg.h - everything: include this or the individual mvg/ headers. */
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
#endif
