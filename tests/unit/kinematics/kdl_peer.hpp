// A SerialChain (chain.hpp) as KDL, the peer library the tests and benches check against. One
// copy, shared by the chain and URDF tests and bench/chain_ik_bench.cpp.
//
// A KDL segment moves its joint first and then applies its tip frame: standard DH is one segment
// per joint; modified DH puts the fixed link transform before the joint, so it is a fixed segment
// followed by the joint with an identity tip. `scale` converts lengths: 1 keeps mm, 1e-3 gives
// metres (what KDL's solvers' default tolerances are written for).
#pragma once

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

#include "arm/kinematics/chain.hpp"

namespace arm::test {

inline KDL::Frame kdl_frame(const Eigen::Isometry3d& t, double scale = 1.0) {
    const Eigen::Matrix3d& r = t.linear();
    const Eigen::Vector3d p = scale * t.translation();
    return KDL::Frame(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0),
                                    r(2, 1), r(2, 2)),
                      KDL::Vector(p.x(), p.y(), p.z()));
}

inline Eigen::Isometry3d eigen_pose(const KDL::Frame& f, double scale = 1.0) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
        t.translation()[r] = f.p(r) * scale;
        for (int c = 0; c < 3; ++c) t.linear()(r, c) = f.M(r, c);
    }
    return t;
}

inline KDL::Chain kdl_chain(const SerialChain& c, double scale = 1.0) {
    KDL::Chain k;
    k.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), kdl_frame(c.base, scale)));
    for (const ChainJoint& j : c.joints) {
        const KDL::Joint joint(j.type == JointType::revolute ? KDL::Joint::RotZ : KDL::Joint::TransZ);
        const double a = j.dh.a * scale, d = j.dh.d * scale;
        if (c.convention == DhConvention::standard) {
            k.addSegment(KDL::Segment(joint, KDL::Frame::DH(a, j.dh.alpha, d, j.dh.theta_offset)));
        } else {
            k.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None),
                                      KDL::Frame::DH_Craig1989(a, j.dh.alpha, d, j.dh.theta_offset)));
            k.addSegment(KDL::Segment(joint, KDL::Frame::Identity()));
        }
    }
    k.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), kdl_frame(c.tool, scale)));
    return k;
}

//! q in KDL's units: a prismatic joint's mm scaled like the lengths.
inline KDL::JntArray kdl_joints(const SerialChain& c, const ChainVector& q, double scale = 1.0) {
    KDL::JntArray jq(static_cast<unsigned>(c.joints.size()));
    for (unsigned i = 0; i < jq.rows(); ++i)
        jq(i) = q[i] * (c.joints[i].type == JointType::prismatic ? scale : 1.0);
    return jq;
}

}  // namespace arm::test
