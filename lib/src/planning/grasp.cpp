#include "arm/planning/grasp.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "arm/base/checked_int.hpp"
#include "arm/kinematics/ik.hpp"

namespace arm {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string deg_list(const JointVector& q) {
    return fmt::format("({:.1f}, {:.1f}, {:.1f}, {:.1f}, {:.1f}) deg", rad_to_deg(q[0]),
                       rad_to_deg(q[1]), rad_to_deg(q[2]), rad_to_deg(q[3]), rad_to_deg(q[4]));
}

// Upper bound on how far any point of the arm moves per radian of any one joint [mm/rad]:
// the whole chain's length.
double arm_length(const Model& m) {
    double L = 0;
    for (const Joint& j : m.joints) L += std::abs(j.dh.d) + std::abs(j.dh.a);
    return L;
}

struct PathResult {
    bool ok = true;
    double clearance = kInf;
    std::string closest;  // "forearm / platform"
    std::string problem;  // what is wrong, when !ok
};

std::string limit_problem(const Model& model, const JointVector& q) {
    if (auto j = first_joint_outside_limits(model, q)) {
        const Joint& jt = model.joints[*j];
        return fmt::format("joint {} ({}) = {:.1f} deg is outside its limits {:.1f}..{:.1f} deg",
                           *j + 1, jt.name, rad_to_deg(q[*j]), rad_to_deg(jt.min), rad_to_deg(jt.max));
    }
    return {};
}

// Samples the straight joint-space path qa → qb (what a controller does for one move) so that
// no point of the arm moves more than check_step_mm between samples.
PathResult check_path(const Model& model, const std::vector<Obstacle>& obstacles,
                      const JointVector& qa, const JointVector& qb, const GraspOptions& opt) {
    PathResult r;
    // Joint limits form a box in joint space: both ends inside keeps the whole line inside.
    for (const JointVector* q : {&qa, &qb}) {
        std::string p = limit_problem(model, *q);
        if (!p.empty()) {
            r.ok = false;
            r.problem = p;
            return r;
        }
    }
    const double max_delta = (qb - qa).cwiseAbs().maxCoeff();
    // Steps of at most check_step_mm at the arm's tip; a count no int holds (a NaN among the
    // inputs) is a failed check, never a skipped one.
    const auto steps = checked_round<int>(
        std::ceil(max_delta * arm_length(model) / std::max(opt.check_step_mm, 1e-3)));
    if (!steps) {
        r.ok = false;
        r.problem = "the collision check cannot be sampled (a step count beyond any integer)";
        return r;
    }
    const int n = std::max(1, *steps);
    for (int i = 0; i <= n; ++i) {
        const JointVector q = qa + (qb - qa) * (static_cast<double>(i) / n);
        Clearance c = arm_clearance(model, q, obstacles);
        if (c.obstacle < 0) continue;
        if (c.distance < r.clearance) {
            r.clearance = c.distance;
            r.closest = fmt::format("{} / {}", c.link, obstacles[c.obstacle].name);
        }
        if (collides(c, opt.clearance_mm)) {
            r.ok = false;
            r.problem = c.distance <= 0
                            ? fmt::format("the {} hits the {} at q = {}", c.link,
                                          obstacles[c.obstacle].name, deg_list(q))
                            : fmt::format("the {} comes within {:.1f} mm of the {} (clearance "
                                          "{:.1f} mm wanted) at q = {}",
                                          c.link, c.distance, obstacles[c.obstacle].name,
                                          opt.clearance_mm, deg_list(q));
            return r;
        }
    }
    return r;
}

struct Transit {
    bool ok = false;
    std::array<int, kThesisJointCount> order{};
    bool preferred = true;
    std::vector<PlanStep> steps;
    std::string problem;  // of the preferred order, when nothing worked
    int orders_tried = 0;
};

// Joint by joint from `from` to `to`: the preferred order first, then (alternatives) every
// other permutation. A move depends only on which joints have already moved and which joint
// moves, so 5 · 2⁴ = 80 distinct moves cover all 120 orders: each is checked once.
Transit find_transit(const Model& model, const std::vector<Obstacle>& obstacles,
                     const JointVector& from, const JointVector& to,
                     const std::array<int, kThesisJointCount>& preferred, StepKind kind,
                     const GraspOptions& opt) {
    Transit t;
    if (opt.together) {
        t.order = preferred;
        t.orders_tried = 1;
        PathResult r = check_path(model, obstacles, from, to, opt);
        if (!r.ok) {
            t.problem = fmt::format("{} (all joints together): {}",
                                    kind == StepKind::transit ? "transit" : "return", r.problem);
            return t;
        }
        PlanStep s;
        s.kind = kind;
        s.joint = -1;
        s.q = to;
        s.position = fk_position(model, to);
        s.clearance = r.clearance;
        s.closest = r.closest;
        t.steps.push_back(s);
        t.ok = true;
        return t;
    }
    std::vector<std::array<int, kThesisJointCount>> orders = {preferred};
    if (opt.alternatives) {
        std::array<int, kThesisJointCount> p = {0, 1, 2, 3, 4};
        do {
            if (p != preferred) orders.push_back(p);
        } while (std::next_permutation(p.begin(), p.end()));
    }
    std::array<std::optional<PathResult>, 32 * kThesisJointCount> memo;
    auto config = [&](unsigned mask) {
        JointVector q = from;
        for (int j = 0; j < kThesisJointCount; ++j)
            if (mask & (1u << j)) q[j] = to[j];
        return q;
    };
    for (size_t k = 0; k < orders.size(); ++k) {
        const auto& order = orders[k];
        ++t.orders_tried;
        unsigned mask = 0;
        std::vector<PlanStep> steps;
        std::string problem;
        for (int j : order) {
            const unsigned next = mask | (1u << j);
            if (std::abs(to[j] - from[j]) < 1e-12) {
                mask = next;
                continue;
            }
            auto& slot = memo[mask * kThesisJointCount + j];
            if (!slot) slot = check_path(model, obstacles, config(mask), config(next), opt);
            if (!slot->ok) {
                problem = fmt::format("{} θ{} (joint {} to {:.1f} deg): {}",
                                      kind == StepKind::transit ? "transit" : "return", j + 1,
                                      j + 1, rad_to_deg(to[j]), slot->problem);
                break;
            }
            PlanStep s;
            s.kind = kind;
            s.joint = j;
            s.q = config(next);
            s.position = fk_position(model, s.q);
            s.clearance = slot->clearance;
            s.closest = slot->closest;
            steps.push_back(s);
            mask = next;
        }
        if (problem.empty()) {
            t.ok = true;
            t.order = order;
            t.preferred = k == 0;
            t.steps = std::move(steps);
            return t;
        }
        if (k == 0) t.problem = problem;
    }
    return t;
}

struct Candidate {
    JointVector q;
    Eigen::Vector3d approach;  // reached, unit
    double approach_error = 0;
};

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b));
}

void add_candidate(std::vector<Candidate>& out, const Model& model, const Eigen::Vector3d& target,
                   const JointVector& q, const std::optional<Eigen::Vector3d>& wanted) {
    if (first_joint_outside_limits(model, q)) return;
    Eigen::Isometry3d T = forward_kinematics(model, q);
    if ((T.translation() - target).norm() > 1e-3) return;  // not a solution of this target
    for (const Candidate& c : out)
        if ((c.q - q).cwiseAbs().maxCoeff() < 1e-6) return;
    Candidate c;
    c.q = q;
    c.approach = T.linear().col(2);
    c.approach_error = wanted ? angle_between(*wanted, c.approach) : 0.0;
    out.push_back(c);
}

// Grasp configurations for the target, nearest home first: for each wanted approach, the IK
// answer and the other branches of the same pose (ik_pose_all); for "any", the position IK
// at a range of elbow swivel angles.
std::vector<Candidate> grasp_candidates(const Model& model, const Eigen::Vector3d& target,
                                        const Eigen::Vector3d& up, const GraspOptions& opt,
                                        std::string& why_none) {
    std::vector<Candidate> out;
    const JointVector& home = opt.home;
    std::vector<Eigen::Vector3d> wanted;
    if (opt.approach == ApproachPreference::above) {
        wanted.push_back(-up);
    } else if (opt.approach == ApproachPreference::horizontal) {
        // Level approaches a (a ⊥ up) the arm reaches exactly: the elbow sits d5 back along a
        // and d3 from the shoulder, |p - d5 a| = d3, so p·a = (|p|² + d5² - d3²) / (2 d5)
        // =: c. With h the level part of p, p·a = |h| cos φ (φ from h): two answers.
        const double d3 = model.joints[2].dh.d, d5 = model.joints[4].dh.d;
        const Eigen::Vector3d h = target - target.dot(up) * up;
        const double c = (target.squaredNorm() + d5 * d5 - d3 * d3) / (2.0 * d5);
        if (h.norm() > 1e-6) {
            const Eigen::Vector3d e1 = h.normalized(), e2 = up.cross(e1);
            if (std::abs(c) <= h.norm()) {
                const double phi = std::acos(c / h.norm());
                wanted.push_back(std::cos(phi) * e1 + std::sin(phi) * e2);
                wanted.push_back(std::cos(phi) * e1 - std::sin(phi) * e2);
            } else {
                wanted.push_back(e1);  // no exact level approach: the nearest to level and radial
            }
        } else {
            wanted.push_back(-up.unitOrthogonal());
        }
    }
    std::string last_message;
    auto take = [&](const IkResult& r, const std::optional<Eigen::Vector3d>& w) {
        if (r.status != IkStatus::ok) {
            last_message = r.message;
            return;
        }
        add_candidate(out, model, target, r.q, w);
        std::array<JointVector, 4> sols;
        int n = ik_pose_all(model, forward_kinematics(model, r.q), r.q, sols);
        for (int i = 0; i < n; ++i) add_candidate(out, model, target, sols[i], w);
    };
    if (wanted.empty()) {
        take(ik_position(model, target, home), std::nullopt);
        for (int s = -180; s < 180; s += 30) {
            PositionIkOptions o;
            o.swivel = deg_to_rad(s);
            take(ik_position(model, target, home, o), std::nullopt);
        }
    } else {
        for (const auto& w : wanted) take(ik_approach(model, target, w, home), w);
    }
    // Exact approaches first, then the nearest to home in joint space (the thesis's
    // "shortest path").
    std::stable_sort(out.begin(), out.end(), [&](const Candidate& a, const Candidate& b) {
        double ea = std::round(rad_to_deg(a.approach_error) * 10), eb = std::round(rad_to_deg(b.approach_error) * 10);
        if (ea != eb) return ea < eb;
        return (a.q - home).cwiseAbs().sum() < (b.q - home).cwiseAbs().sum();
    });
    if (out.empty())
        why_none = last_message.empty() ? "the IK found no configuration within the joint limits"
                                        : last_message;
    return out;
}

PlanStep make_step(const Model& model, StepKind kind, const JointVector& q, const PathResult& r) {
    PlanStep s;
    s.kind = kind;
    s.q = q;
    s.position = fk_position(model, q);
    s.clearance = r.clearance;
    s.closest = r.closest;
    return s;
}

// Why the arm cannot reach `target` at all, or nothing.
std::optional<std::string> unreachable_target(const Model& model, const Eigen::Vector3d& target) {
    const double d3 = model.joints[2].dh.d, d5 = model.joints[4].dh.d;
    const double dist = target.norm();
    if (!target.allFinite()) return "the target is not a finite point";
    if (dist > d3 + d5 || dist < std::abs(d3 - d5))
        return fmt::format(
            "the target ({:.1f}, {:.1f}, {:.1f}) mm is out of reach: {:.1f} mm from the "
            "shoulder, the arm reaches {:.1f} to {:.1f} mm",
            target.x(), target.y(), target.z(), dist, std::abs(d3 - d5), d3 + d5);
    return std::nullopt;
}

// One grasp candidate's pre-grasp, grasp and lift configurations and their paths.
struct Prepared {
    bool ok = false;
    std::string problem;
    JointVector pre, grasp, lift;
    PathResult approach, lift_path;
};

Prepared prepare_candidate(const Model& model, const std::vector<Obstacle>& obstacles,
                           const Eigen::Vector3d& target, const Eigen::Vector3d& up,
                           const Candidate& candidate, const GraspOptions& opt) {
    Prepared p;
    p.grasp = candidate.q;
    // A 5-joint arm cannot keep the whole orientation while translating (the elbow would
    // leave its sphere), so pre-grasp and lift keep the approach direction as nearly as the
    // arm allows, on the grasp configuration's branch (seeded from it).
    const Eigen::Vector3d& a = candidate.approach;
    const Eigen::Vector3d pre_p = target - opt.pre_grasp_mm * a;
    const Eigen::Vector3d lift_p = target + opt.lift_mm * up;
    PositionIkOptions keep_roll;
    keep_roll.roll = p.grasp[kThesisJointCount - 1];
    IkResult pre = ik_approach(model, pre_p, a, p.grasp, keep_roll);
    if (pre.status != IkStatus::ok) {
        p.problem = fmt::format("pre-grasp ({:.0f} mm back along the approach): {}",
                                opt.pre_grasp_mm, pre.message);
        return p;
    }
    IkResult lift = ik_approach(model, lift_p, a, p.grasp, keep_roll);
    if (lift.status != IkStatus::ok) {
        p.problem = fmt::format("lift ({:.0f} mm up): {}", opt.lift_mm, lift.message);
        return p;
    }
    p.pre = pre.q;
    p.lift = lift.q;
    p.approach = check_path(model, obstacles, p.pre, p.grasp, opt);
    if (!p.approach.ok) {
        p.problem = "grasp (pre-grasp to grasp): " + p.approach.problem;
        return p;
    }
    p.lift_path = check_path(model, obstacles, p.grasp, p.lift, opt);
    if (!p.lift_path.ok) {
        p.problem = "lift: " + p.lift_path.problem;
        return p;
    }
    p.ok = true;
    return p;
}

// The plan's steps: home, gripper open, the transit, grasp, gripper close, lift, the return.
std::vector<PlanStep> plan_steps(const Model& model, const std::vector<Obstacle>& obstacles,
                                 const Prepared& p, const Transit& go, const Transit& back,
                                 const PathResult& home_check, const GraspOptions& opt) {
    std::vector<PlanStep> steps;
    steps.push_back(make_step(model, StepKind::home, opt.home, home_check));
    steps.push_back(make_step(model, StepKind::gripper_open, opt.home, home_check));
    for (auto& s : go.steps) steps.push_back(s);
    steps.push_back(make_step(model, StepKind::grasp, p.grasp, p.approach));
    // Closing the gripper does not move the arm: its clearance is the grasp pose's.
    PathResult still = check_path(model, obstacles, p.grasp, p.grasp, opt);
    steps.push_back(make_step(model, StepKind::gripper_close, p.grasp, still));
    steps.push_back(make_step(model, StepKind::lift, p.lift, p.lift_path));
    if (opt.return_home)
        for (auto& s : back.steps) steps.push_back(s);
    return steps;
}

// The transit there and, if asked, back for one prepared candidate; false (and the problem in
// first_problem, if it has none yet) when either collides in every order tried.
bool find_transits(const Model& model, const std::vector<Obstacle>& obstacles, const Prepared& p,
                   const GraspOptions& opt, Transit& go, Transit& back, int& attempts,
                   std::string& first_problem) {
    go = find_transit(model, obstacles, opt.home, p.pre, opt.order, StepKind::transit, opt);
    attempts += go.orders_tried;
    if (!go.ok) {
        if (first_problem.empty())
            first_problem = opt.together ? go.problem
                                         : fmt::format("in the order {}, {}",
                                                       joint_order_text(opt.order), go.problem);
        return false;
    }
    std::array<int, kThesisJointCount> back_order;
    std::reverse_copy(go.order.begin(), go.order.end(), back_order.begin());
    if (opt.return_home) {
        back = find_transit(model, obstacles, p.lift, opt.home, back_order,
                            StepKind::return_transit, opt);
        attempts += back.orders_tried;
        if (!back.ok) {
            if (first_problem.empty()) first_problem = back.problem;
            return false;
        }
    }
    return true;
}

std::string no_plan_message(const std::string& first_problem, size_t candidates, int attempts,
                            const GraspOptions& opt) {
    return fmt::format(
        "no collision-free plan: {}{}", first_problem,
        opt.alternatives
            ? fmt::format(" (tried {} grasp configuration{}{}: {} attempts, none clear)",
                          candidates, candidates == 1 ? "" : "s",
                          opt.together ? ", all joints together" : " and every joint order",
                          attempts)
            : " (alternatives disabled)");
}

}  // namespace

std::string step_label(const PlanStep& s) {
    switch (s.kind) {
        case StepKind::home: return "home";
        case StepKind::gripper_open: return "gripper open";
        case StepKind::transit:
            return s.joint < 0 ? "transit (all)" : fmt::format("transit θ{}", s.joint + 1);
        case StepKind::grasp: return "grasp";
        case StepKind::gripper_close: return "gripper close";
        case StepKind::lift: return "lift";
        case StepKind::return_transit:
            return s.joint < 0 ? "return (all)" : fmt::format("return θ{}", s.joint + 1);
    }
    return "?";
}

PlanOutcome plan_grasp(const Model& model, const std::vector<Obstacle>& obstacles,
                       const Eigen::Vector3d& target, const Eigen::Vector3d& up_in,
                       const GraspOptions& opt) {
    PlanOutcome out;
    // The planner's transit orders, the IK it calls and the link names are the thesis's.
    if (!has_thesis_structure(model)) {
        out.message = fmt::format("the grasp planner needs a model of the thesis's joint structure; {} "
                                  "is not ({})",
                                  model.name, thesis_structure_problem(model));
        return out;
    }
    const Eigen::Vector3d up = up_in.normalized();
    if (auto why = unreachable_target(model, target)) {
        out.message = *why;
        return out;
    }
    // Home itself must be clear, or no plan starting there is safe.
    PathResult home_check = check_path(model, obstacles, opt.home, opt.home, opt);
    if (!home_check.ok) {
        out.message = fmt::format("home: {}", home_check.problem);
        return out;
    }
    std::string why_none;
    std::vector<Candidate> candidates = grasp_candidates(model, target, up, opt, why_none);
    if (candidates.empty()) {
        out.message = fmt::format("no grasp configuration for ({:.1f}, {:.1f}, {:.1f}) mm: {}",
                                  target.x(), target.y(), target.z(), why_none);
        return out;
    }
    if (!opt.alternatives) candidates.resize(1);
    std::vector<Prepared> prepared;
    for (const Candidate& c : candidates)
        prepared.push_back(prepare_candidate(model, obstacles, target, up, c, opt));

    std::string first_problem;
    int attempts = 0;
    for (size_t i = 0; i < candidates.size(); ++i) {
        const Prepared& p = prepared[i];
        if (!p.ok) {
            ++attempts;
            if (first_problem.empty()) first_problem = p.problem;
            continue;
        }
        Transit go, back;
        if (!find_transits(model, obstacles, p, opt, go, back, attempts, first_problem)) continue;
        GraspPlan& plan = out.plan;
        plan.steps = plan_steps(model, obstacles, p, go, back, home_check, opt);
        plan.order = go.order;
        plan.together = opt.together;
        plan.preferred_order = go.preferred;
        plan.target = target;
        plan.approach = candidates[i].approach;
        plan.approach_error = candidates[i].approach_error;
        plan.candidate = static_cast<int>(i);
        plan.candidates = static_cast<int>(candidates.size());
        plan.grasp_q = p.grasp;
        plan.first_problem = !first_problem.empty() ? first_problem
                             : go.preferred       ? std::string()
                                                  : fmt::format("in the order {}, {}",
                                                                joint_order_text(opt.order), go.problem);
        plan.min_clearance = kInf;
        for (auto& s : plan.steps) plan.min_clearance = std::min(plan.min_clearance, s.clearance);
        out.ok = true;
        out.attempts = attempts;
        return out;
    }
    out.attempts = attempts;
    out.message = no_plan_message(first_problem, candidates.size(), attempts, opt);
    return out;
}

PlanOutcome plan_grasp_mirrored(const Model& partner, const std::vector<Obstacle>& obstacles,
                                const Eigen::Vector3d& target, const Eigen::Vector3d& up,
                                const GraspOptions& options) {
    auto mx = [](const Eigen::Vector3d& v) { return Eigen::Vector3d(-v.x(), v.y(), v.z()); };
    Model mirrored = partner;
    for (Joint& j : mirrored.joints) {
        double lo = j.min, hi = j.max;
        j.min = -hi;
        j.max = -lo;
    }
    std::vector<Obstacle> mob;
    for (const Obstacle& o : obstacles) mob.push_back(mirrored_x(o));
    GraspOptions mopt = options;
    mopt.home = -options.home;
    PlanOutcome out = plan_grasp(mirrored, mob, mx(target), mx(up), mopt);
    if (out.ok) {
        GraspPlan& plan = out.plan;
        for (PlanStep& s : plan.steps) {
            s.q = -s.q;
            s.position = fk_position(partner, s.q);
        }
        plan.grasp_q = -plan.grasp_q;
        plan.target = target;
        plan.approach = mx(plan.approach);
        if (verify_plan(partner, obstacles, plan, options).empty()) return out;
    }
    return plan_grasp(partner, obstacles, target, up, options);
}

std::string verify_plan(const Model& model, const std::vector<Obstacle>& obstacles,
                        const GraspPlan& plan, const GraspOptions& options) {
    if (plan.steps.empty()) return "the plan has no steps";
    if (!has_thesis_structure(model)) return "the model is not of the thesis's joint structure";
    JointVector prev = plan.steps.front().q;
    for (const PlanStep& s : plan.steps) {
        PathResult r = check_path(model, obstacles, prev, s.q, options);
        if (!r.ok) return fmt::format("{}: {}", step_label(s), r.problem);
        if (s.kind == StepKind::transit || s.kind == StepKind::return_transit) {
            for (int j = 0; j < kThesisJointCount; ++j)
                if (s.joint >= 0 && j != s.joint && std::abs(s.q[j] - prev[j]) > 1e-12)
                    return fmt::format("{}: joint {} moves too", step_label(s), j + 1);
        }
        prev = s.q;
    }
    return {};
}

std::string joint_order_text(const std::array<int, kThesisJointCount>& order) {
    std::string s;
    for (int j : order) s += fmt::format("{}θ{}", s.empty() ? "" : " ", j + 1);
    return s;
}

bool parse_joint_order(const std::string& text, std::array<int, kThesisJointCount>& order,
                       std::string& error) {
    std::vector<int> joints;
    for (char c : text) {
        if (c == ',' || c == ' ' || c == '-') continue;
        if (c < '1' || c > '5') {
            error = fmt::format("'{}' is not a joint order (expected the joints 1..5 each once, "
                                "e.g. 4,2,1,3,5)",
                                text);
            return false;
        }
        joints.push_back(c - '1');
    }
    std::array<int, kThesisJointCount> seen{};
    for (int j : joints) ++seen[j];
    if (joints.size() != kThesisJointCount ||
        std::any_of(seen.begin(), seen.end(), [](int n) { return n != 1; })) {
        error = fmt::format("'{}' is not a joint order (expected the joints 1..5 each once, e.g. "
                            "4,2,1,3,5)",
                            text);
        return false;
    }
    std::copy(joints.begin(), joints.end(), order.begin());
    return true;
}

}  // namespace arm
