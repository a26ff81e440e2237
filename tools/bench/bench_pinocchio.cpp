// bench_pinocchio: armctl's generated osc_terms against Pinocchio's leanest equivalent
// sequence in one process, on the same model file (issue 15; `make bench-pinocchio`,
// optional, never part of make test).
//
// Usage: bench_pinocchio MODEL(.urdf|.xml) libARM.so ARM [batches [FRAME]]
//
// The armctl arm is loaded with dlopen (ABI-checked), so this one C++ program (minutes
// and GBs to compile) serves every arm. Pinocchio loads the model file with its own
// parser (URDF, or MJCF); joints that are not the arm's (the Jaco2's fingers) are
// locked at their reference position (buildReducedModel). The EE is the frame named
// like armctl's EE frame (an MJCF site, or the URDF link armctl used), or FRAME (a body:
// Pinocchio 4.1's MJCF parser places a site's origin but not its orientation, so the
// random arms use their last body). Before timing,
// T, J (LOCAL_WORLD_ALIGNED = armctl's rows vx vy vz wx wy wz in world axes), M, g and
// C dq (nonLinearEffects - g) are compared at 64 random states; the largest relative
// difference must be <= 1e-9 or the program exits 1. Timed, in alternating batches of
// 16 calls over the same 256 random states: armctl osc_terms(EE) against crba(WORLD) +
// updateFramePlacement + getFrameJacobian + nonLinearEffects (the Pinocchio sequence
// that yields T, J, M and g + C dq). Prints bench: lines like bench_arms.c.
#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/parsers/mjcf.hpp>
#include <pinocchio/parsers/urdf.hpp>

extern "C" {
#include "armctl/model.h"
#include "bench_timing.h"
}

namespace pin = pinocchio;

static double uniform(unsigned long long *s, double lo, double hi)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return lo + (hi - lo) * (double)(*s >> 11) * (1.0 / 9007199254740992.0);
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        std::fprintf(stderr, "usage: %s MODEL libARM.so ARM [batches]\n", argv[0]);
        return 2;
    }
    const std::string path = argv[1], arm_name = argv[3];
    const int batches = argc > 4 ? std::atoi(argv[4]) : 2000;
    void *lib = dlopen(argv[2], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { std::fprintf(stderr, "bench_pinocchio: %s\n", dlerror()); return 1; }
    const armctl_model *a = (const armctl_model *)dlsym(lib, (arm_name + "_model").c_str());
    if (!a || !armctl_model_abi_ok(a)) { std::fprintf(stderr, "bench_pinocchio: no ABI-compatible %s_model\n", arm_name.c_str()); return 1; }
    const int n = a->ndof;

    pin::Model full;
    if (path.size() > 5 && path.substr(path.size() - 5) == ".urdf")
        pin::urdf::buildModel(path, full);
    else
        pin::mjcf::buildModel(path, full);
    // lock every joint that is not one of the arm's, at the model's reference configuration
    std::vector<pin::JointIndex> lock;
    for (pin::JointIndex j = 1; j < (pin::JointIndex)full.njoints; ++j) {
        bool ours = false;
        for (int i = 0; i < n; ++i)
            ours = ours || full.names[j] == a->joint_names[i];
        if (!ours) lock.push_back(j);
    }
    Eigen::VectorXd qref = pin::neutral(full);
    if (full.referenceConfigurations.count("qpos0")) qref = full.referenceConfigurations["qpos0"];
    pin::Model model = lock.empty() ? full : pin::buildReducedModel(full, lock, qref);
    pin::Data data(model);
    if (model.nv != n) { std::fprintf(stderr, "bench_pinocchio: nv %d != ndof %d\n", model.nv, n); return 1; }
    std::vector<int> iq(n), iv(n);
    for (int i = 0; i < n; ++i) {
        const pin::JointIndex j = model.getJointId(a->joint_names[i]);
        if (j >= (pin::JointIndex)model.njoints) { std::fprintf(stderr, "no joint %s\n", a->joint_names[i]); return 1; }
        iq[i] = model.idx_qs[j];
        iv[i] = model.idx_vs[j];
    }
    int af = a->ee_frame;   // armctl's frame id
    if (argc > 5) {
        af = -1;
        for (int f = 0; f < a->nframes; ++f)
            if (std::string(a->frame_names[f]) == argv[5]) af = f;
        if (af < 0) { std::fprintf(stderr, "bench_pinocchio: no frame %s in %s\n", argv[5], arm_name.c_str()); return 1; }
    }
    const char *ee = a->frame_names[af];
    pin::FrameIndex fid = model.getFrameId(ee);
    if (fid >= model.frames.size()) { std::fprintf(stderr, "bench_pinocchio: no frame %s in %s\n", ee, path.c_str()); return 1; }
    // armctl's q is MuJoCo's qpos; Pinocchio's MJCF parser may place joints at q = qpos - ref:
    // pick the offset that makes T agree (checked below to 1e-9 either way)
    Eigen::VectorXd off = Eigen::VectorXd::Zero(model.nq);
    if (model.referenceConfigurations.count("qpos0")) off = model.referenceConfigurations["qpos0"];

    const int NS = 256;
    std::vector<Eigen::VectorXd> Q(NS), V(NS);
    std::vector<std::vector<double>> qa(NS, std::vector<double>(n)), va(NS, std::vector<double>(n));
    unsigned long long rng = 0x9E3779B97F4A7C15ULL;
    for (int k = 0; k < NS; ++k) {
        Q[k] = pin::neutral(model);
        V[k] = Eigen::VectorXd::Zero(model.nv);
        for (int i = 0; i < n; ++i) {
            qa[k][i] = uniform(&rng, -3.14159, 3.14159);
            va[k][i] = uniform(&rng, -2.0, 2.0);
        }
    }
    double T[16], J[6 * 16], M[256], g[16], c[16];
    Eigen::MatrixXd Jp(6, model.nv);
    auto pin_state = [&](int k, const Eigen::VectorXd &o) {
        for (int i = 0; i < n; ++i) {
            Q[k][iq[i]] = qa[k][i] - o[iq[i]];
            V[k][iv[i]] = va[k][i];
        }
    };
    auto worst_T = [&](const Eigen::VectorXd &o) {
        double e = 0;
        for (int k = 0; k < 8; ++k) {
            pin_state(k, o);
            a->T(qa[k].data(), af, T);
            pin::framesForwardKinematics(model, data, Q[k]);
            const pin::SE3 &X = data.oMf[fid];
            for (int r = 0; r < 3; ++r) {
                e = std::max(e, std::fabs(T[4 * r + 3] - X.translation()[r]));
                for (int s = 0; s < 3; ++s) e = std::max(e, std::fabs(T[4 * r + s] - X.rotation()(r, s)));
            }
        }
        return e;
    };
    if (worst_T(off) > worst_T(Eigen::VectorXd::Zero(model.nq))) off.setZero();
    for (int k = 0; k < NS; ++k) pin_state(k, off);

    // cross-check
    double eT = 0, eJ = 0, eM = 0, eg = 0, ec = 0;
    for (int k = 0; k < 64; ++k) {
        a->osc_terms(qa[k].data(), va[k].data(), af, NULL, T, J, M, g, c);
        // exactly the timed sequence (crba WORLD also fills oMi and the joint Jacobians)
        pin::crba(model, data, Q[k], pin::Convention::WORLD);
        data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
        pin::updateFramePlacement(model, data, fid);
        Jp.setZero();
        pin::getFrameJacobian(model, data, fid, pin::LOCAL_WORLD_ALIGNED, Jp);
        Eigen::VectorXd nle = pin::nonLinearEffects(model, data, Q[k], V[k]);
        const pin::SE3 X = data.oMf[fid];
        Eigen::VectorXd gp = pin::computeGeneralizedGravity(model, data, Q[k]);
        double sM = 1, sg = 1, sc = 1;
        for (int i = 0; i < n; ++i) {
            sg = std::max(sg, std::fabs(gp[iv[i]]));
            sc = std::max(sc, std::fabs(nle[iv[i]] - gp[iv[i]]));
            for (int j = 0; j < n; ++j) sM = std::max(sM, std::fabs(data.M(iv[i], iv[j])));
        }
        for (int r = 0; r < 3; ++r) {
            eT = std::max(eT, std::fabs(T[4 * r + 3] - X.translation()[r]));
            for (int s = 0; s < 3; ++s) eT = std::max(eT, std::fabs(T[4 * r + s] - X.rotation()(r, s)));
        }
        for (int i = 0; i < n; ++i) {
            eg = std::max(eg, std::fabs(g[i] - gp[iv[i]]) / sg);
            ec = std::max(ec, std::fabs(c[i] - (nle[iv[i]] - gp[iv[i]])) / sc);
            for (int r = 0; r < 6; ++r) eJ = std::max(eJ, std::fabs(J[r * n + i] - Jp(r, iv[i])));
            for (int j = 0; j < n; ++j) eM = std::max(eM, std::fabs(M[i * n + j] - data.M(iv[i], iv[j])) / sM);
        }
    }
    std::printf("bench: %s_pinocchio_check maxdiff_T=%.2g maxdiff_J=%.2g maxdiff_M=%.2g maxdiff_g=%.2g "
                "maxdiff_Cdq=%.2g tol=1e-9 pinocchio=%s\n", arm_name.c_str(), eT, eJ, eM, eg, ec, PINOCCHIO_VERSION);
    if (!(eT <= 1e-9 && eJ <= 1e-9 && eM <= 1e-9 && eg <= 1e-9 && ec <= 1e-9)) {
        std::fprintf(stderr, "bench_pinocchio: %s: armctl and Pinocchio disagree (see the check line)\n", arm_name.c_str());
        return 1;
    }

    // timing, alternating batches
    const int B = 16;
    std::vector<double> ta(batches), tp(batches);
    double sink = 0;
    int k = 0;
    for (int r = 0; r < 200; ++r) {
        a->osc_terms(qa[r % NS].data(), va[r % NS].data(), af, NULL, T, J, M, g, c);
        pin::crba(model, data, Q[r % NS], pin::Convention::WORLD);
    }
    for (int b = 0; b < batches; ++b) {
        double t0 = bench_now_us();
        for (int j = 0; j < B; ++j) {
            const int s = (k + j) % NS;
            a->osc_terms(qa[s].data(), va[s].data(), af, NULL, T, J, M, g, c);
        }
        double t1 = bench_now_us();
        for (int j = 0; j < B; ++j) {
            const int s = (k + j) % NS;
            pin::crba(model, data, Q[s], pin::Convention::WORLD);
            pin::updateFramePlacement(model, data, fid);
            pin::getFrameJacobian(model, data, fid, pin::LOCAL_WORLD_ALIGNED, Jp);
            pin::nonLinearEffects(model, data, Q[s], V[s]);
        }
        double t2 = bench_now_us();
        ta[b] = (t1 - t0) / B;
        tp[b] = (t2 - t1) / B;
        k = (k + B) % NS;
        sink += M[0] + J[0] + data.nle[0] + Jp(0, 0) + data.M(0, 0);
    }
    double ma, pa, mp, pp;
    bench_stats(ta.data(), batches, &ma, &pa);
    bench_stats(tp.data(), batches, &mp, &pp);
    std::printf("bench: %s_pinocchio_sequence median_us=%.4f p99_us=%.4f nv=%d\n", arm_name.c_str(), mp, pp, model.nv);
    std::printf("bench: %s_osc_terms median_us=%.4f p99_us=%.4f vs=pinocchio ratio=%.2f\n", arm_name.c_str(), ma, pa,
                mp / ma);
    if (sink == 12345.678) std::printf("#\n");
    return 0;
}
