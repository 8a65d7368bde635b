#include "arm/model/calibration.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <sstream>

#include "arm/model/toml_file.hpp"
#include "model/field_ranges.hpp"
#include "model/toml_reader.hpp"

namespace arm {

namespace {

// ---- Built-in defaults ----------------------------------------------------------------------
//
// ASSUMPTIONS, documented in docs/grasping.md and in each printed file: the thesis gives no
// camera-to-arm transform and no platform dimensions.
//
// Base frame of the right DC arm as armkit reads it: at q = 0 the arm hangs straight down
// along +z (FK(0) = (0, 0, 740)), +y points forward (Table 5.2's destination lies 422 mm
// ahead), +x to the robot's left. Camera (figure 4.9, Table 4.6: negative is right of and
// below the origin): +x left, +y up, +z forward. So base x = camera x, base y = camera z,
// base z = -camera y. The translation makes the thesis's bottle grasp point (76.35, 1.62,
// 438.5) camera mm land on Table 5.2's destination (35.6, 421.8, -58.3) base mm.
const Eigen::Vector3d kBottleCamera(76.35, 1.62, 438.5);
const Eigen::Vector3d kBottleBase(35.6, 421.8, -58.3);

// The tray's two grasp points (Table 4.6) are mirror images about the robot's middle plane,
// which therefore lies at camera x = (281.1 + (-145.8)) / 2 = 67.65 mm.
constexpr double kRobotMidplaneCameraX = (281.1 - 145.8) / 2.0;

Eigen::Matrix3d default_rotation() {
    Eigen::Matrix3d R;
    R << 1, 0, 0,   // base x = camera x (left)
        0, 0, 1,    // base y = camera z (forward)
        0, -1, 0;   // base z = -camera y (down)
    return R;
}

Calibration dc_arm_default() {
    Calibration c;
    c.name = "dc-arm-default";
    c.model = "dc-arm";
    c.note =
        "ASSUMED, not measured: the thesis gives no camera-to-arm transform. Rotation from "
        "figure 4.9's axes (camera x left, y up, z forward; base x left, y forward, z down); "
        "translation chosen so the bottle grasp point (76.35, 1.62, 438.5) camera mm maps to "
        "Table 5.2's destination (35.6, 421.8, -58.3) base mm. Platform sizes are guesses. "
        "Calibrate a real robot with arm-calib.";
    const Eigen::Matrix3d R = default_rotation();
    c.camera_to_base.linear() = R;
    c.camera_to_base.translation() = kBottleBase - R * kBottleCamera;
    // The tray shelf (the robot's third layer) in front of the arm. Its top is 35 mm below the
    // shoulder: the tray's rim (camera y = -62.2, base z = 5.5) stands 29.5 mm above it, the
    // bottle's grasp point 93 mm. It starts 200 mm ahead of the shoulder (the hanging arm is
    // clear of it) and is 100 mm thick.
    c.obstacles.push_back({"platform", Box{{-360, 200, 35}, {420, 700, 135}}});
    // The robot's body behind the shoulder plane.
    c.obstacles.push_back({"body", HalfSpace{{0, -150, 0}, {0, -1, 0}}});
    return c;
}

Calibration ai_arm_default() {
    Calibration c = dc_arm_default();
    c.name = "ai-arm-default";
    c.model = "ai-arm";
    c.note =
        "ASSUMED, not measured: the AI-Robot Arm taken as mounted like the DC right arm "
        "(same camera-to-base transform and platform as dc-arm-default; Table 5.1 is "
        "inconsistent and not used). Calibrate a real robot with arm-calib.";
    return c;
}

Calibration dc_arm_left_default() {
    Calibration c = mirrored_calibration(dc_arm_default(), kRobotMidplaneCameraX,
                                         "dc-arm-left-default", "dc-arm-left");
    c.note =
        "ASSUMED, not measured: the mirror image of dc-arm-default about the robot's middle "
        "plane, camera x = 67.65 mm (midway between the tray's grasp points of Table 4.6), so "
        "the tray's two grasp points are mirror images in the two arms' base frames. "
        "Calibrate a real robot with arm-calib.";
    return c;
}

// ---- TOML reading -------------------------------------------------------------------------

// camera_to_base: an orthonormal rotation (re-orthonormalised to rounding) and a translation.
Eigen::Isometry3d read_camera_to_base(const TomlReader& r, const toml::node* tn) {
    const toml::table& t = r.table(tn, "camera_to_base");
    r.only_keys(t, {"rotation", "translation_mm"}, "camera_to_base");
    const toml::node* rn = r.need(t, "rotation", "camera_to_base.rotation", tn);
    auto rows = rn->as_array();
    if (!rows || rows->size() != 3)
        r.fail(rn, "camera_to_base.rotation", "must be three rows of three numbers");
    Eigen::Matrix3d rotation;
    for (int row = 0; row < 3; ++row)
        rotation.row(row) =
            r.vec3(rows->get(row), fmt::format("camera_to_base.rotation[{}]", row),
                   field_range::kComponent).transpose();
    // Printed rotations carry 12 decimals; a hand-typed one may be rounder. Beyond 1e-6 it
    // is not a rotation and the user must fix it rather than have it silently repaired.
    if ((rotation * rotation.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6)
        r.fail(rn, "camera_to_base.rotation", "must be orthonormal (R Rᵀ = I within 1e-6)");
    if (rotation.determinant() < 0)
        r.fail(rn, "camera_to_base.rotation",
               "has determinant -1: a reflection, not a rotation (check the axis signs)");
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(rotation, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Isometry3d camera_to_base = Eigen::Isometry3d::Identity();
    camera_to_base.linear() = svd.matrixU() * svd.matrixV().transpose();
    camera_to_base.translation() =
        r.vec3(r.need(t, "translation_mm", "camera_to_base.translation_mm", tn),
               "camera_to_base.translation_mm", field_range::kPositionMm);
    return camera_to_base;
}

Box read_box(const TomlReader& r, const toml::table& t, const std::string& path,
             const toml::node* node) {
    Box box{r.vec3(r.need(t, "box_min_mm", path + ".box_min_mm", node), path + ".box_min_mm",
                   field_range::kPositionMm),
            r.vec3(r.need(t, "box_max_mm", path + ".box_max_mm", node), path + ".box_max_mm",
                   field_range::kPositionMm)};
    if (!(box.min.array() < box.max.array()).all())
        r.fail(t.get("box_max_mm"), path + ".box_max_mm",
               "must be greater than box_min_mm in x, y and z");
    return box;
}

HalfSpace read_plane(const TomlReader& r, const toml::table& t, const std::string& path,
                     const toml::node* node) {
    HalfSpace plane{
        r.vec3(r.need(t, "plane_point_mm", path + ".plane_point_mm", node), path + ".plane_point_mm",
               field_range::kPositionMm),
        r.vec3(r.need(t, "plane_normal", path + ".plane_normal", node), path + ".plane_normal",
               field_range::kComponent)};
    const double length = plane.normal.norm();
    if (!(length > 1e-9)) r.fail(t.get("plane_normal"), path + ".plane_normal", "must not be zero");
    plane.normal /= length;
    return plane;
}

// Obstacle `number` (counting from 1): a box or a plane.
Obstacle read_obstacle(const TomlReader& r, const toml::node* node, size_t number) {
    const std::string path = fmt::format("obstacle[{}]", number);
    const toml::table& t = r.table(node, path);
    r.only_keys(t, {"name", "box_min_mm", "box_max_mm", "plane_point_mm", "plane_normal"}, path);
    Obstacle o;
    o.name = t.get("name") ? r.string(t.get("name"), path + ".name")
                           : fmt::format("obstacle {}", number);
    const bool box = t.get("box_min_mm") || t.get("box_max_mm");
    const bool plane = t.get("plane_point_mm") || t.get("plane_normal");
    if (box == plane)
        r.fail(node, path,
               "must be a box (box_min_mm, box_max_mm) or a plane (plane_point_mm, "
               "plane_normal), not both or neither");
    if (box)
        o.shape = read_box(r, t, path, node);
    else
        o.shape = read_plane(r, t, path, node);
    return o;
}

Calibration read_calibration(const TomlReader& r, const toml::table& root) {
    r.only_keys(root, {"name", "model", "note", "camera_to_base", "obstacle"}, "");
    Calibration c;
    if (auto v = root.get("name")) c.name = r.string(v, "name");
    if (auto v = root.get("model")) c.model = r.string(v, "model");
    if (auto v = root.get("note")) c.note = r.string(v, "note");
    c.camera_to_base = read_camera_to_base(r, r.need(root, "camera_to_base", "camera_to_base", nullptr));
    if (auto on = root.get("obstacle")) {
        auto arr = on->as_array();
        if (!arr) r.fail(on, "obstacle", "must be [[obstacle]] tables");
        for (size_t i = 0; i < arr->size(); ++i) c.obstacles.push_back(read_obstacle(r, arr->get(i), i + 1));
    }
    return c;
}

std::string num(double v, int decimals) {
    if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0;  // never "-0.000"
    std::string s = fmt::format("{:.{}f}", v, decimals);
    // Trim trailing zeros but keep one decimal so TOML reads a float.
    while (s.size() > 2 && s.back() == '0' && s[s.size() - 2] != '.') s.pop_back();
    return s;
}

std::string vec(const Eigen::Vector3d& v, int decimals) {
    return fmt::format("[{}, {}, {}]", num(v.x(), decimals), num(v.y(), decimals), num(v.z(), decimals));
}

}  // namespace

const std::vector<std::string>& builtin_calibration_names() {
    static const std::vector<std::string> names = {"ai-arm", "dc-arm", "dc-arm-left"};
    return names;
}

std::optional<Calibration> builtin_calibration(std::string_view model_name) {
    if (model_name == "dc-arm") return dc_arm_default();
    if (model_name == "dc-arm-left") return dc_arm_left_default();
    if (model_name == "ai-arm") return ai_arm_default();
    return std::nullopt;
}

Calibration parse_calibration_toml(std::string_view text, const std::string& origin) {
    try {
        return read_calibration(TomlReader(origin), parse_toml_text(text, origin));
    } catch (const TomlError& e) {
        throw CalibrationError(e.what());
    }
}

Calibration load_calibration_file(const std::string& path) {
    std::string text;
    if (!read_text_file(path, text))
        throw CalibrationError(fmt::format("{}: cannot open the calibration file", path));
    return parse_calibration_toml(text, path);
}

std::string calibration_to_toml(const Calibration& c) {
    std::ostringstream o;
    o << "# armkit calibration: camera frame -> arm base frame, base = R * camera + t (mm).\n"
         "# Camera frame (thesis figure 4.9): origin at the right camera, x to the left, y up,\n"
         "# z forward along the view. Obstacles are in the arm's base frame: boxes are\n"
         "# axis-aligned; a plane's solid side is the side its normal points to.\n";
    o << fmt::format("name = {}\n", toml_basic_string(c.name));
    o << fmt::format("model = {}\n", toml_basic_string(c.model));
    if (!c.note.empty()) o << fmt::format("note = {}\n", toml_basic_string(c.note));
    const Eigen::Matrix3d R = c.camera_to_base.linear();
    o << "\n[camera_to_base]\nrotation = [\n";
    for (int r = 0; r < 3; ++r)
        o << fmt::format("  {},\n", vec(R.row(r).transpose(), 12));
    o << "]\n";
    o << fmt::format("translation_mm = {}\n", vec(c.camera_to_base.translation(), 6));
    for (const Obstacle& ob : c.obstacles) {
        o << fmt::format("\n[[obstacle]]\nname = {}\n", toml_basic_string(ob.name));
        if (auto* b = std::get_if<Box>(&ob.shape)) {
            o << fmt::format("box_min_mm = {}\nbox_max_mm = {}\n", vec(b->min, 6), vec(b->max, 6));
        } else {
            auto& h = std::get<HalfSpace>(ob.shape);
            o << fmt::format("plane_point_mm = {}\nplane_normal = {}   # points into the solid\n",
                             vec(h.point, 6), vec(h.normal, 12));
        }
    }
    return o.str();
}

Calibration mirrored_calibration(const Calibration& c, double mirror_x_mm, std::string name,
                                 std::string model) {
    // The partner arm sees camera point p where this arm sees its camera mirror image
    // S p + (2m, 0, 0), reflected by M across the base's x = 0 plane:
    // base' = M (R (S p + 2m e_x) + t) = (M R S) p + M (2m R e_x + t). M R S is a rotation.
    const Eigen::Matrix3d M = Eigen::Vector3d(-1, 1, 1).asDiagonal();
    const Eigen::Matrix3d S = M;
    const Eigen::Matrix3d R = c.camera_to_base.linear();
    Calibration out;
    out.name = std::move(name);
    out.model = std::move(model);
    out.note = c.note;
    out.camera_to_base.linear() = M * R * S;
    out.camera_to_base.translation() =
        M * (2.0 * mirror_x_mm * R.col(0) + c.camera_to_base.translation());
    for (const Obstacle& ob : c.obstacles) out.obstacles.push_back(mirrored_x(ob));
    return out;
}

}  // namespace arm
