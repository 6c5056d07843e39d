// tools/bench_geom.cc - mvg geom vs OpenCV on the same noisy synthetic
// two-view scenes: normalized 8-point F (findFundamentalMat FM_8POINT),
// linear triangulation (triangulatePoints), camera decomposition
// (decomposeProjectionMatrix).  Accuracy against the noise-free truth and
// time per call; medians over scenes.  Built only by `make bench`
// (mk/geom.mk); needs libopencv-dev.
//
//   build/double/tools/bench_geom [n_scenes] [n_points] [sigma_px]
//
// Last line: "geom vs OpenCV: F error ratio X, triangulation error ratio Y,
// time ratio Z" (mvg / OpenCV; Z is the geometric mean of the three
// per-call median time ratios).
#include <opencv2/core.hpp>
#include <opencv2/calib3d.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>
extern "C" {
#include "mvg/core.h"
#include "mvg/camera.h"
#include "mvg/rotation.h"
#include "mvg/fundamental.h"
#include "mvg/triangulate.h"
}

typedef std::chrono::steady_clock clk;

static double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// camera at centre C looking at the origin
static void look_at(const double C[3], double roll, double R[9], double t[3])
{
    double z[3], up[3] = {0, 0, 1}, x[3], y[3], n;
    n = std::sqrt(C[0] * C[0] + C[1] * C[1] + C[2] * C[2]);
    for (int i = 0; i < 3; i++) z[i] = -C[i] / n;
    if (std::fabs(z[2]) > 0.9) { up[0] = 1; up[2] = 0; }
    x[0] = up[1] * z[2] - up[2] * z[1]; x[1] = up[2] * z[0] - up[0] * z[2]; x[2] = up[0] * z[1] - up[1] * z[0];
    n = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    for (int i = 0; i < 3; i++) x[i] /= n;
    y[0] = z[1] * x[2] - z[2] * x[1]; y[1] = z[2] * x[0] - z[0] * x[2]; y[2] = z[0] * x[1] - z[1] * x[0];
    double c = std::cos(roll), s = std::sin(roll);
    for (int i = 0; i < 3; i++) {
        R[i] = c * x[i] + s * y[i];
        R[3 + i] = -s * x[i] + c * y[i];
        R[6 + i] = z[i];
    }
    for (int i = 0; i < 3; i++) t[i] = -(R[3 * i] * C[0] + R[3 * i + 1] * C[1] + R[3 * i + 2] * C[2]);
}

struct Scene {
    double P[24], K[9], R[9], C[3];
    std::vector<double> X, x, xt;   // points, noisy and true images (view-major)
};

static void make_scene(mvg_rng *r, int np, double sigma, Scene &s)
{
    s.X.resize(3 * np); s.x.resize(4 * np); s.xt.resize(4 * np);
    for (int i = 0; i < np; i++) {
        double p[3], n2;
        do {
            n2 = 0;
            for (int k = 0; k < 3; k++) { p[k] = mvg_rng_range(r, -1, 1); n2 += p[k] * p[k]; }
        } while (n2 > 1);
        for (int k = 0; k < 3; k++) s.X[3 * i + k] = p[k];
    }
    for (int v = 0; v < 2; v++) {
        double C[3], n2 = 0, R[9], t[3], K[9];
        for (int k = 0; k < 3; k++) { C[k] = mvg_rng_gauss(r); n2 += C[k] * C[k]; }
        double d = 5 * mvg_rng_range(r, 0.8, 1.2) / std::sqrt(n2);
        for (int k = 0; k < 3; k++) C[k] *= d;
        look_at(C, mvg_rng_range(r, -1, 1), R, t);
        mvg_camera_k_hartley(800 + mvg_rng_range(r, -50, 50), 760 + mvg_rng_range(r, -50, 50), 3,
                             320 + mvg_rng_range(r, -10, 10), 240 + mvg_rng_range(r, -10, 10), K);
        mvg_camera_compose(K, R, t, s.P + 12 * v);
        if (v == 1) {
            std::copy(K, K + 9, s.K); std::copy(R, R + 9, s.R); std::copy(C, C + 3, s.C);
        }
        mvg_camera_project(s.P + 12 * v, np, s.X.data(), 3, s.xt.data() + 2 * np * v, 2, nullptr);
        for (int i = 0; i < 2 * np; i++)
            s.x[2 * np * v + i] = s.xt[2 * np * v + i] + sigma * mvg_rng_gauss(r);
    }
}

// mean Sampson distance (px) of the noise-free matches under F (x2^T F x1 = 0)
static double f_error(const double F[9], int np, const std::vector<double> &xt)
{
    std::vector<double> d(np);
    mvg_fundamental_sampson(F, np, xt.data(), 2, xt.data() + 2 * np, 2, d.data());
    double s = 0;
    for (double e : d) s += e;
    return s / np;
}

int main(int argc, char **argv)
{
    int ns = argc > 1 ? std::atoi(argv[1]) : 200;
    int np = argc > 2 ? std::atoi(argv[2]) : 100;
    double sigma = argc > 3 ? std::atof(argv[3]) : 1.0;
    if (sizeof(mvg_real) != sizeof(double)) {
        std::printf("bench_geom: build the library in double (REAL=double)\n");
        return 1;
    }
    cv::setNumThreads(1);
    size_t wsb = std::max(mvg_fundamental_8pt_workspace(np),
                          std::max(mvg_triangulate_dlt_workspace(2), mvg_camera_decompose_workspace()));
    std::vector<unsigned char> wsbuf(wsb);
    mvg_arena ws;
    mvg_rng rng;
    mvg_rng_seed(&rng, 2026);
    std::vector<double> fe_m, fe_c, te_m, te_c, te_r, de_m, de_c;
    std::vector<double> tf_m, tf_c, tt_m, tt_c, td_m, td_c;
    const int reps = 20;
    for (int sc = 0; sc < ns; sc++) {
        Scene s;
        make_scene(&rng, np, sigma, s);
        // ---- 8-point F
        double F[9];
        mvg_arena_init(&ws, wsbuf.data(), wsbuf.size());
        auto t0 = clk::now();
        for (int k = 0; k < reps; k++)
            if (mvg_fundamental_8pt(np, s.x.data(), 2, s.x.data() + 2 * np, 2, F, &ws) != MVG_OK) return 1;
        tf_m.push_back(std::chrono::duration<double>(clk::now() - t0).count() / reps);
        fe_m.push_back(f_error(F, np, s.xt));
        std::vector<cv::Point2d> p1(np), p2(np);
        for (int i = 0; i < np; i++) {
            p1[i] = cv::Point2d(s.x[2 * i], s.x[2 * i + 1]);
            p2[i] = cv::Point2d(s.x[2 * np + 2 * i], s.x[2 * np + 2 * i + 1]);
        }
        cv::Mat Fc;
        t0 = clk::now();
        for (int k = 0; k < reps; k++) Fc = cv::findFundamentalMat(p1, p2, cv::FM_8POINT);
        tf_c.push_back(std::chrono::duration<double>(clk::now() - t0).count() / reps);
        double Fcv[9];
        for (int i = 0; i < 9; i++) Fcv[i] = Fc.at<double>(i / 3, i % 3);
        fe_c.push_back(f_error(Fcv, np, s.xt));
        // ---- linear triangulation, every point from the two noisy views
        std::vector<double> Xm(3 * np);
        t0 = clk::now();
        for (int k = 0; k < reps; k++)
            for (int i = 0; i < np; i++) {
                double xo[4] = {s.x[2 * i], s.x[2 * i + 1], s.x[2 * np + 2 * i], s.x[2 * np + 2 * i + 1]};
                if (mvg_triangulate_dlt(2, s.P, xo, 2, nullptr, &Xm[3 * i], &ws) != MVG_OK) return 1;
            }
        tt_m.push_back(std::chrono::duration<double>(clk::now() - t0).count() / reps / np);
        cv::Mat P1(3, 4, CV_64F, s.P), P2(3, 4, CV_64F, s.P + 12), X4;
        cv::Mat m1(2, np, CV_64F), m2(2, np, CV_64F);
        for (int i = 0; i < np; i++) {
            m1.at<double>(0, i) = p1[i].x; m1.at<double>(1, i) = p1[i].y;
            m2.at<double>(0, i) = p2[i].x; m2.at<double>(1, i) = p2[i].y;
        }
        t0 = clk::now();
        for (int k = 0; k < reps; k++) cv::triangulatePoints(P1, P2, m1, m2, X4);
        tt_c.push_back(std::chrono::duration<double>(clk::now() - t0).count() / reps / np);
        double em = 0, ec = 0, er = 0;
        for (int i = 0; i < np; i++) {
            double w = X4.at<double>(3, i), Xr[3] = {Xm[3 * i], Xm[3 * i + 1], Xm[3 * i + 2]};
            double xo[4] = {s.x[2 * i], s.x[2 * i + 1], s.x[2 * np + 2 * i], s.x[2 * np + 2 * i + 1]};
            mvg_triangulate_refine(2, s.P, xo, 2, nullptr, Xr, nullptr, nullptr);
            for (int k = 0; k < 3; k++) {
                double a = Xm[3 * i + k] - s.X[3 * i + k], b = X4.at<double>(k, i) / w - s.X[3 * i + k];
                double c = Xr[k] - s.X[3 * i + k];
                em += a * a; ec += b * b; er += c * c;
            }
        }
        te_m.push_back(std::sqrt(em / np));
        te_c.push_back(std::sqrt(ec / np));
        te_r.push_back(std::sqrt(er / np));
        // ---- decomposition of the exact camera 2
        double K[9], R[9], t[3], C[3], scale;
        t0 = clk::now();
        for (int k = 0; k < reps; k++)
            if (mvg_camera_decompose(s.P + 12, K, R, t, C, &scale, &ws) != MVG_OK) return 1;
        td_m.push_back(std::chrono::duration<double>(clk::now() - t0).count() / reps);
        cv::Mat Kc, Rc, Tc;
        t0 = clk::now();
        for (int k = 0; k < reps; k++) cv::decomposeProjectionMatrix(P2, Kc, Rc, Tc);
        td_c.push_back(std::chrono::duration<double>(clk::now() - t0).count() / reps);
        double dm = 0, dc = 0, kn = 0;
        Kc /= Kc.at<double>(2, 2);
        for (int i = 0; i < 9; i++) {
            dm += (K[i] - s.K[i]) * (K[i] - s.K[i]);
            dc += (Kc.at<double>(i / 3, i % 3) - s.K[i]) * (Kc.at<double>(i / 3, i % 3) - s.K[i]);
            kn += s.K[i] * s.K[i];
        }
        for (int i = 0; i < 3; i++) {
            double cc = Tc.at<double>(i) / Tc.at<double>(3);
            dm += (C[i] - s.C[i]) * (C[i] - s.C[i]);
            dc += (cc - s.C[i]) * (cc - s.C[i]);
        }
        de_m.push_back(std::sqrt(dm / kn));
        de_c.push_back(std::sqrt(dc / kn));
    }
    double X = median(fe_m) / median(fe_c), Y = median(te_m) / median(te_c);
    double zf = median(tf_m) / median(tf_c), zt = median(tt_m) / median(tt_c);
    double zd = median(td_m) / median(td_c), Z = std::cbrt(zf * zt * zd);
    std::printf("bench_geom: %d scenes x %d points, 2 views, sigma %.2f px, OpenCV %s, medians\n",
                ns, np, sigma, CV_VERSION);
    std::printf("8-point F        mean Sampson of true matches (px): mvg %.4f  OpenCV %.4f  | "
                "time/call us: mvg %.2f  OpenCV %.2f\n",
                median(fe_m), median(fe_c), 1e6 * median(tf_m), 1e6 * median(tf_c));
    std::printf("triangulation    RMS 3-D error (scene radius 1): mvg DLT %.5f  OpenCV %.5f  "
                "(mvg DLT+refine %.5f) | time/point us: mvg %.3f  OpenCV %.3f\n",
                median(te_m), median(te_c), median(te_r), 1e6 * median(tt_m), 1e6 * median(tt_c));
    std::printf("decomposition    relative K,C error (exact P): mvg %.2e  OpenCV %.2e  | "
                "time/call us: mvg %.2f  OpenCV %.2f\n",
                median(de_m), median(de_c), 1e6 * median(td_m), 1e6 * median(td_c));
    std::printf("time ratios (mvg/OpenCV): F %.3f, triangulation %.3f, decomposition %.3f\n", zf, zt, zd);
    std::printf("geom vs OpenCV: F error ratio %.3f, triangulation error ratio %.3f, time ratio %.3f\n",
                X, Y, Z);
    return 0;
}
