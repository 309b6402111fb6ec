// simbody_peer — an independent cross-check of gaussrx, built on Simbody.
//
// Reads one gaussrx request document (docs: request-format.md), builds the same
// carrier-plus-loads system in Simbody at this instant, realizes accelerations
// and prints the joint reactions and body accelerations in the shape of
// gaussrx's response (response-format.md): joints[].force/moment (force of the
// carrier on the load at the pole, couple, carrier axes) and
// accelerations.carrier/loads (own axes). It also prints the least-constraint
// energy ΔZ body by body, and for a frictionless `options.release` the state
// after separation (released loads become free bodies).
//
//   simbody_peer FILE|-        exit 0: printed a solution, or {"status":"skipped"}
//                              exit 2: unreadable or unsupported input
//   simbody_peer --time K FILE|-
//                              times K per-instant solves of the same model (for
//                              make bench): one JSON line, see run_timing
//
// Model (physics.md §1-§3, §6):
//   - Ground = carrier frame at this instant: the carrier is a Free mobilizer
//     with identity pose, u = (ω0, 0). Carrier-axes outputs need no rotation.
//   - each load is a child of the carrier with its mobilizer frames at the pole:
//     F on the carrier at pole.carrier, M on the load at pole.load, with
//     R_CF chosen so the mobilizer's axis is the joint axis and R_BM = C_i R_CF,
//     so that X_FM = identity at q = 0 and the load's orientation is C_iᵀ.
//       fixed → Weld, spherical → Ball, revolute → Pin (F's z), prismatic →
//       Slider (F's x), cylindrical → Cylinder (F's z), planar and custom →
//       FunctionBased (rotations about, and translations along, the free
//       directions; a custom joint with every direction held → Weld).
//   - Simbody's u are set to the relative angular velocity C_iᵀω_i − ω0 and the
//     pole's relative velocity, decomposed on the mobilizer's axes.
//   - a custom joint with two free rotations holds a direction n fixed in the
//     carrier; Simbody's two-rotation sequence (a body-fixed cardan) adds
//     θ̇1θ̇2 a1×a2 to the relative angular acceleration. Taking a1 along the
//     relative angular velocity makes θ̇2 = 0 at this instant, so the two
//     constraints coincide (physics.md §2) for every admissible velocity.
//   - active forces and moments (own axes) are rotated to Ground and applied
//     at the centre of mass (the body origin); gravity adds m·g to bodies given
//     by `active`; a `free_acceleration` body gets F = m·a and
//     M = I ω̇_a + ω×Iω, the loads that produce exactly those free accelerations.
//
// Simbody facts this relies on (Debian libsimbody-dev 3.7): calcMobilizerReactionForces
// returns, per body, the reaction of its mobilizer *on that body* at its M frame
// origin, expressed in Ground — i.e. gaussrx's (R_i, M_i) — as checked on the
// fixtures. Build without -DNDEBUG (Debian's Simbody crashes otherwise).

#include <Simbody.h>
#include <jansson.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <time.h>
#include <vector>

using namespace SimTK;

namespace {

// ---- input model ---------------------------------------------------------

struct BodyIn {
    std::string name;
    double mass = 0;
    Mat33 inertia;          // own axes, about the centre of mass
    Vec3 omega;             // absolute angular velocity, own axes
    bool has_omega = false;
    bool free_acc = false;  // given by free_acceleration instead of active
    Vec3 force, moment;     // active, own axes (gravity not yet added)
    Vec3 acc_lin, acc_ang;  // free_acceleration, own axes
};

struct JointIn {
    std::string type;
    Vec3 pole_load, pole_carrier, axis, v_rel;
    std::vector<Vec3> held_t, held_r;  // custom: constrained directions (unit)
    bool friction = false;
};

struct LoadIn {
    BodyIn body;
    Mat33 C;  // carrier axes -> load axes
    JointIn joint;
};

struct Request {
    BodyIn carrier;
    std::vector<LoadIn> loads;
    Vec3 gravity;
    bool release = false;
    std::vector<bool> released;  // per load
};

struct Unsupported : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// ---- JSON helpers ----------------------------------------------------------

double num(const json_t* v, const std::string& where) {
    if (!json_is_number(v)) throw std::runtime_error(where + ": expected a number");
    return json_number_value(v);
}

Vec3 vec3(const json_t* v, const std::string& where) {
    if (!json_is_array(v) || json_array_size(v) != 3)
        throw std::runtime_error(where + ": expected 3 numbers");
    Vec3 r;
    for (int i = 0; i < 3; ++i) r[i] = num(json_array_get(v, i), where);
    return r;
}

Vec3 vec3_or(const json_t* obj, const char* key, const Vec3& dflt, const std::string& where) {
    const json_t* v = obj ? json_object_get(obj, key) : nullptr;
    return v ? vec3(v, where + "/" + key) : dflt;
}

Mat33 mat33(const json_t* v, const std::string& where) {
    if (!json_is_array(v) || json_array_size(v) != 3)
        throw std::runtime_error(where + ": expected 3 rows");
    Mat33 m;
    for (int i = 0; i < 3; ++i) {
        Vec3 row = vec3(json_array_get(v, i), where);
        for (int j = 0; j < 3; ++j) m(i, j) = row[j];
    }
    return m;
}

json_t* jvec(const Vec3& v) {
    json_t* a = json_array();
    for (int i = 0; i < 3; ++i) json_array_append_new(a, json_real(v[i]));
    return a;
}

// ---- small linear algebra ---------------------------------------------------

// Nearest rotation (polar factor) by the Newton iteration R <- (R + R^-T)/2.
Mat33 nearest_rotation(Mat33 R) {
    for (int k = 0; k < 50; ++k) {
        Mat33 next = 0.5 * (R + (~R).invert());
        double d = (next - R).norm();
        R = next;
        if (d < 1e-16) break;
    }
    return R;
}

// Quaternion [w,x,y,z] -> C = R(q)^T (request-format.md).
Mat33 c_from_quaternion(Vec4 q) {
    q /= q.norm();
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    Mat33 R(1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
            2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
            2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y));
    return ~R;
}

Vec3 unit(const Vec3& v) { return v / v.norm(); }

// A unit vector perpendicular to the unit vector a.
Vec3 perp(const Vec3& a) {
    Vec3 t = std::fabs(a[0]) < 0.6 ? Vec3(1, 0, 0) : (std::fabs(a[1]) < 0.6 ? Vec3(0, 1, 0) : Vec3(0, 0, 1));
    return unit(t - dot(t, a) * a);
}

// Rotation whose column `col` is the unit vector a (the other two complete a
// right-handed orthonormal frame).
Rotation frame_with_axis(const Vec3& a, int col) {
    Vec3 u = unit(a), v = perp(u), w = cross(u, v);
    Mat33 m;
    // columns (col, col+1, col+2) cyclic = (u, v, w): keeps it right-handed
    for (int i = 0; i < 3; ++i) {
        m(i, col) = u[i];
        m(i, (col + 1) % 3) = v[i];
        m(i, (col + 2) % 3) = w[i];
    }
    return Rotation(m, true);
}

// Orthonormal basis of the orthogonal complement of span(held) (held: 0..3
// independent unit vectors).
std::vector<Vec3> complement(const std::vector<Vec3>& held) {
    switch (held.size()) {
        case 0: return {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
        case 1: {
            Vec3 a = perp(held[0]);
            return {a, cross(held[0], a)};
        }
        case 2: return {unit(cross(held[0], held[1]))};
        default: return {};
    }
}

// Complete an orthonormal set of 0..3 vectors to three.
std::vector<Vec3> complete(std::vector<Vec3> v) {
    if (v.empty()) v.push_back(Vec3(1, 0, 0));
    if (v.size() == 1) v.push_back(perp(v[0]));
    if (v.size() == 2) v.push_back(unit(cross(v[0], v[1])));
    return v;
}

// ---- parsing -------------------------------------------------------------

BodyIn parse_body(const json_t* b, const std::string& where, bool is_carrier) {
    BodyIn out;
    if (!json_is_object(b)) throw std::runtime_error(where + ": expected an object");
    const json_t* name = json_object_get(b, "name");
    out.name = json_is_string(name) ? json_string_value(name) : (is_carrier ? "carrier" : "");
    out.mass = num(json_object_get(b, "mass"), where + "/mass");
    const json_t* in = json_object_get(b, "inertia");
    if (json_is_array(in) && json_array_size(in) == 3 && json_is_number(json_array_get(in, 0))) {
        Vec3 d = vec3(in, where + "/inertia");
        out.inertia = Mat33(0);
        for (int i = 0; i < 3; ++i) out.inertia(i, i) = d[i];
    } else {
        Mat33 m = mat33(in, where + "/inertia");
        out.inertia = 0.5 * (m + ~m);
    }
    const json_t* w = json_object_get(b, "angular_velocity");
    if (w) {
        out.omega = vec3(w, where + "/angular_velocity");
        out.has_omega = true;
    } else {
        out.omega = Vec3(0);
    }
    const json_t* act = json_object_get(b, "active");
    const json_t* fa = json_object_get(b, "free_acceleration");
    out.force = vec3_or(act, "force", Vec3(0), where + "/active");
    out.moment = vec3_or(act, "moment", Vec3(0), where + "/active");
    if (fa) {
        out.free_acc = true;
        out.acc_lin = vec3_or(fa, "linear", Vec3(0), where + "/free_acceleration");
        out.acc_ang = vec3_or(fa, "angular", Vec3(0), where + "/free_acceleration");
    }
    return out;
}

std::vector<Vec3> unit_list(const json_t* v, const std::string& where) {
    std::vector<Vec3> out;
    if (!v) return out;
    if (!json_is_array(v)) throw std::runtime_error(where + ": expected a list");
    for (size_t i = 0; i < json_array_size(v); ++i)
        out.push_back(unit(vec3(json_array_get(v, i), where)));
    return out;
}

Request parse_request(const json_t* doc) {
    Request r;
    r.carrier = parse_body(json_object_get(doc, "carrier"), "/carrier", true);
    r.gravity = vec3_or(doc, "gravity", Vec3(0), "");
    const json_t* loads = json_object_get(doc, "loads");
    if (!json_is_array(loads) || json_array_size(loads) == 0)
        throw std::runtime_error("/loads: expected a non-empty list");
    for (size_t i = 0; i < json_array_size(loads); ++i) {
        const json_t* l = json_array_get(loads, i);
        std::string where = "/loads/" + std::to_string(i);
        LoadIn load;
        load.body = parse_body(l, where, false);
        const json_t* o = json_object_get(l, "orientation");
        if (!o) {
            load.C = Mat33(1);
        } else if (json_is_object(o)) {
            const json_t* q = json_object_get(o, "quaternion");
            if (!json_is_array(q) || json_array_size(q) != 4)
                throw std::runtime_error(where + "/orientation: expected quaternion");
            Vec4 qv;
            for (int k = 0; k < 4; ++k) qv[k] = num(json_array_get(q, k), where);
            load.C = c_from_quaternion(qv);
        } else {
            load.C = nearest_rotation(mat33(o, where + "/orientation"));
        }
        const json_t* j = json_object_get(l, "joint");
        if (!json_is_object(j)) throw std::runtime_error(where + "/joint: expected an object");
        const json_t* t = json_object_get(j, "type");
        if (!json_is_string(t)) throw std::runtime_error(where + "/joint/type: expected a string");
        load.joint.type = json_string_value(t);
        const json_t* pole = json_object_get(j, "pole");
        load.joint.pole_load = vec3(json_object_get(pole, "load"), where + "/joint/pole/load");
        load.joint.pole_carrier = vec3(json_object_get(pole, "carrier"), where + "/joint/pole/carrier");
        const json_t* axis = json_object_get(j, "axis");
        load.joint.axis = axis ? unit(vec3(axis, where + "/joint/axis")) : Vec3(0, 0, 1);
        load.joint.v_rel = vec3_or(j, "relative_velocity", Vec3(0), where + "/joint");
        const json_t* c = json_object_get(j, "constrained");
        if (c) {
            load.joint.held_t = unit_list(json_object_get(c, "translation"), where + "/joint/constrained/translation");
            load.joint.held_r = unit_list(json_object_get(c, "rotation"), where + "/joint/constrained/rotation");
        }
        const json_t* fr = json_object_get(j, "friction");
        if (fr) {
            double mu = num(json_object_get(fr, "coefficient"), where + "/joint/friction/coefficient");
            load.joint.friction = mu > 0;
        }
        // a load's angular velocity defaults to the carrier's (no relative turning)
        if (!load.body.has_omega) load.body.omega = load.C * r.carrier.omega;
        r.loads.push_back(load);
    }
    r.released.assign(r.loads.size(), false);
    const json_t* opts = json_object_get(doc, "options");
    const json_t* rel = opts ? json_object_get(opts, "release") : nullptr;
    if (rel) {
        r.release = true;
        if (json_is_string(rel) && std::strcmp(json_string_value(rel), "all") == 0) {
            r.released.assign(r.loads.size(), true);
        } else if (json_is_array(rel)) {
            for (size_t k = 0; k < json_array_size(rel); ++k) {
                const char* n = json_string_value(json_array_get(rel, k));
                bool found = false;
                for (size_t i = 0; n && i < r.loads.size(); ++i)
                    if (r.loads[i].body.name == n) r.released[i] = found = true;
                if (!found) throw std::runtime_error("/options/release: unknown load name");
            }
        } else {
            throw std::runtime_error("/options/release: expected \"all\" or a list");
        }
    }
    return r;
}

// ---- the Simbody model -------------------------------------------------------

// Held directions of a named joint type, carrier axes (request-format.md table).
void held_directions(const JointIn& j, std::vector<Vec3>& ht, std::vector<Vec3>& hr) {
    const Vec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
    const std::vector<Vec3> all = {X, Y, Z}, perp_e = {perp(j.axis), cross(j.axis, perp(j.axis))};
    const std::string& t = j.type;
    if (t == "fixed") { ht = all; hr = all; }
    else if (t == "spherical") { ht = all; hr = {}; }
    else if (t == "revolute") { ht = all; hr = perp_e; }
    else if (t == "prismatic") { ht = perp_e; hr = all; }
    else if (t == "cylindrical") { ht = perp_e; hr = perp_e; }
    else if (t == "planar") { ht = {j.axis}; hr = all; }
    else if (t == "custom") { ht = j.held_t; hr = j.held_r; }
    else throw std::runtime_error("unknown joint type " + t);
}

struct Built {
    MultibodySystem system;
    SimbodyMatterSubsystem matter;
    GeneralForceSubsystem forces;
    Force::DiscreteForces discrete;
    MobilizedBody carrier;
    std::vector<MobilizedBody> loads;
    // How to set each load's u: u[k] = dot(rate_axis[k], ω_rel) or dot(.., v_rel)
    struct Rate { bool angular; Vec3 axis; };
    std::vector<std::vector<Rate>> rates;
    std::vector<std::string> mobilizer;  // which Simbody mobilizer, for the record
    bool check_inertia = true;  // false: make unphysical inertias physical (timing only), see rigid
    Built() : matter(system), forces(system), discrete(forces, matter) {}
};

bool physical_inertia(const BodyIn& b) { return Inertia::isValidInertiaMatrix(SymMat33(b.inertia)); }

// Simbody (Debian's build, checks on) refuses an inertia whose principal
// moments break the triangle inequality. With check = false (timing only) such
// an inertia I is replaced by I + tr(I)·1, which satisfies it and every
// product bound: the cost of a solve does not depend on the values.
Body::Rigid rigid(const BodyIn& b, bool check = true) {
    if (!check && !physical_inertia(b))
        return Body::Rigid(MassProperties(b.mass, Vec3(0), Inertia(b.inertia + b.inertia.trace() * Mat33(1))));
    return Body::Rigid(MassProperties(b.mass, Vec3(0), Inertia(b.inertia)));
}

// Relative angular velocity C_iᵀω_i − ω_0, carrier axes.
Vec3 omega_rel(const Request& r, const LoadIn& l) { return ~l.C * l.body.omega - r.carrier.omega; }

void add_load(Built& m, const Request& r, size_t i, bool released) {
    const LoadIn& l = r.loads[i];
    const JointIn& j = l.joint;
    std::vector<Built::Rate> rates;
    if (released) {
        // A free body from Ground at the load's pose (physics.md §6: release
        // changes accelerations, not velocities).
        MobilizedBody::Free mb(m.matter.Ground(), Transform(), rigid(l.body, m.check_inertia), Transform());
        m.loads.push_back(mb);
        m.rates.push_back({});
        m.mobilizer.push_back("Free (released)");
        return;
    }
    const std::string& t = j.type;
    Rotation R_CF;  // F frame orientation in the carrier
    std::string kind;
    if (t == "fixed") { kind = "Weld"; R_CF = Rotation(); }
    else if (t == "spherical") { kind = "Ball"; R_CF = Rotation(); }
    else if (t == "revolute") { kind = "Pin"; R_CF = frame_with_axis(j.axis, 2); }
    else if (t == "prismatic") { kind = "Slider"; R_CF = frame_with_axis(j.axis, 0); }
    else if (t == "cylindrical") { kind = "Cylinder"; R_CF = frame_with_axis(j.axis, 2); }
    else if (t == "planar" || t == "custom") { kind = "FunctionBased"; R_CF = Rotation(); }
    else throw std::runtime_error("unknown joint type " + t);

    std::vector<Vec3> ht, hr;
    held_directions(j, ht, hr);
    std::vector<Vec3> free_t = complement(ht), free_r = complement(hr);
    if (kind == "FunctionBased" && free_t.empty() && free_r.empty()) kind = "Weld";

    const Transform X_PF(R_CF, j.pole_carrier);
    const Transform X_BM(Rotation(l.C * R_CF, true), j.pole_load);
    const Body::Rigid body = rigid(l.body, m.check_inertia);
    MobilizedBody& parent = m.carrier;
    if (kind == "Weld") {
        m.loads.push_back(MobilizedBody::Weld(parent, X_PF, body, X_BM));
    } else if (kind == "Ball") {
        m.loads.push_back(MobilizedBody::Ball(parent, X_PF, body, X_BM));
        for (int k = 0; k < 3; ++k) rates.push_back({true, R_CF.col(k).asVec3()});
    } else if (kind == "Pin") {
        m.loads.push_back(MobilizedBody::Pin(parent, X_PF, body, X_BM));
        rates.push_back({true, j.axis});
    } else if (kind == "Slider") {
        m.loads.push_back(MobilizedBody::Slider(parent, X_PF, body, X_BM));
        rates.push_back({false, j.axis});
    } else if (kind == "Cylinder") {
        m.loads.push_back(MobilizedBody::Cylinder(parent, X_PF, body, X_BM));
        rates.push_back({true, j.axis});
        rates.push_back({false, j.axis});
    } else {
        // FunctionBased: spatial coordinates 0..2 rotate about rot_axes (a
        // body-fixed sequence), 3..5 translate along tr_axes (in F = carrier
        // axes). q[0..nr) drive the free rotations in order (Simbody's Hdot
        // for this mobilizer assumes q_k drives rotation k), then the
        // translations. Unused spatial coordinates are constant 0.
        std::vector<Vec3> rot = free_r;
        if (rot.size() == 2) {
            // cardan: first axis along the relative angular velocity (θ̇2 = 0)
            const Vec3 n = hr.size() == 1 ? hr[0] : unit(cross(rot[0], rot[1]));
            Vec3 w = omega_rel(r, l);
            w -= dot(w, n) * n;
            if (w.norm() > 1e-300) {
                rot[0] = unit(w);
                rot[1] = unit(cross(n, rot[0]));
            }
        }
        const int nr = int(rot.size()), nt = int(free_t.size());
        const std::vector<Vec3> rot_axes = complete(rot), tr_axes = complete(free_t);
        Array_<const Function*> fns;
        Array_<Array_<int>> coords;
        Array_<Vec3> axes;
        Vector lin(2);
        lin[0] = 1; lin[1] = 0;
        for (int k = 0; k < 3; ++k) {
            axes.push_back(rot_axes[k]);
            if (k < nr) {
                fns.push_back(new Function::Linear(lin));
                coords.push_back(Array_<int>(1, k));
                rates.push_back({true, rot_axes[k]});
            } else {
                fns.push_back(new Function::Constant(0, 0));
                coords.push_back(Array_<int>());
            }
        }
        for (int k = 0; k < 3; ++k) {
            axes.push_back(tr_axes[k]);
            if (k < nt) {
                fns.push_back(new Function::Linear(lin));
                coords.push_back(Array_<int>(1, nr + k));
                rates.push_back({false, tr_axes[k]});
            } else {
                fns.push_back(new Function::Constant(0, 0));
                coords.push_back(Array_<int>());
            }
        }
        m.loads.push_back(MobilizedBody::FunctionBased(parent, X_PF, body, X_BM, nr + nt, fns, coords, axes));
    }
    m.rates.push_back(rates);
    m.mobilizer.push_back(kind);
}

// Active force and moment on body b in Ground (= carrier axes), at its centre
// of mass. R_GB: own axes -> Ground.
SpatialVec applied(const BodyIn& b, const Mat33& R_GB, const Vec3& g) {
    Vec3 F, M;
    if (b.free_acc) {
        F = b.mass * b.acc_lin;
        M = b.inertia * b.acc_ang + cross(b.omega, b.inertia * b.omega);
        return SpatialVec(R_GB * M, R_GB * F);
    }
    F = R_GB * b.force + b.mass * g;
    M = R_GB * b.moment;
    return SpatialVec(M, F);
}

// Free accelerations (physics.md §1), own axes: (V̇_a, ω̇_a).
void free_accelerations(const BodyIn& b, const Mat33& R_GB, const Vec3& g, Vec3& lin, Vec3& ang) {
    if (b.free_acc) {
        lin = b.acc_lin;
        ang = b.acc_ang;
        return;
    }
    lin = b.force / b.mass + (~R_GB) * g;
    ang = b.inertia.invert() * (b.moment - cross(b.omega, b.inertia * b.omega));
}

struct Solution {
    std::vector<SpatialVec> reaction;  // per load: (moment, force) carrier axes
    std::vector<Vec3> lin, ang;        // per body (0 = carrier): own axes
    std::vector<Vec3> rel_lin, rel_ang;  // per load: relative pole accelerations (carrier axes)
    std::vector<double> dz;            // ΔZ terms per body
    std::vector<std::string> mobilizer;
};

// The model of r at this instant (released loads as free bodies from Ground),
// topology and model realized, q set (0 except the released loads), positions
// realized.
State build(Built& m, const Request& r, const std::vector<bool>& released) {
    m.carrier = MobilizedBody::Free(m.matter.Ground(), Transform(), rigid(r.carrier, m.check_inertia), Transform());
    for (size_t i = 0; i < r.loads.size(); ++i) add_load(m, r, i, released[i]);
    State s = m.system.realizeTopology();
    m.system.realizeModel(s);
    // poses: q = 0 everywhere except the released (free) loads
    for (size_t i = 0; i < r.loads.size(); ++i) {
        if (!released[i]) continue;
        const LoadIn& l = r.loads[i];
        const Vec3 com = l.joint.pole_carrier - ~l.C * l.joint.pole_load;
        m.loads[i].setQToFitTransform(s, Transform(Rotation(~l.C, true), com));
    }
    m.system.realize(s, Stage::Position);
    return s;
}

// The request's velocities as Simbody's u, then realizes velocities.
void set_velocities(Built& m, State& s, const Request& r, const std::vector<bool>& released) {
    m.carrier.setUToFitAngularVelocity(s, r.carrier.omega);
    m.carrier.setUToFitLinearVelocity(s, Vec3(0));
    for (size_t i = 0; i < r.loads.size(); ++i) {
        const LoadIn& l = r.loads[i];
        const Vec3 wr = omega_rel(r, l);
        if (released[i]) {
            // absolute velocity of the load's centre of mass, Ground
            const Vec3 w0 = r.carrier.omega, wi = ~l.C * l.body.omega;
            const Vec3 rho = ~l.C * l.joint.pole_load;  // CoM -> pole, Ground
            const Vec3 vS = cross(w0, l.joint.pole_carrier) + l.joint.v_rel;
            m.loads[i].setUToFitAngularVelocity(s, wi);
            m.loads[i].setUToFitLinearVelocity(s, vS - cross(wi, rho));
            continue;
        }
        const auto& rates = m.rates[i];
        for (size_t k = 0; k < rates.size(); ++k)
            m.loads[i].setOneU(s, int(k), dot(rates[k].axis, rates[k].angular ? wr : l.joint.v_rel));
    }
    m.system.realize(s, Stage::Velocity);
}

// The loads whose relative velocity Simbody sees differs from the request's
// (not in the joint's free directions), in order.
std::vector<size_t> velocity_misfits(const Built& m, const State& s, const Request& r,
                                     const std::vector<bool>& released) {
    std::vector<size_t> out;
    for (size_t i = 0; i < r.loads.size(); ++i) {
        if (released[i]) continue;
        const LoadIn& l = r.loads[i];
        const SpatialVec V = m.loads[i].getMobilizerVelocity(s);  // in F
        const Rotation R_CF = m.loads[i].getInboardFrame(s).R();
        const Vec3 w = R_CF * V[0], v = R_CF * V[1];
        const Vec3 wr = omega_rel(r, l);
        const double scale = 1 + wr.norm() + l.joint.v_rel.norm();
        if ((w - wr).norm() > 1e-9 * scale || (v - l.joint.v_rel).norm() > 1e-9 * scale) out.push_back(i);
    }
    return out;
}

// Every body's applied force in Ground, indexed by MobilizedBodyIndex (Ground 0).
Vector_<SpatialVec> body_forces(const Built& m, const Request& r) {
    Vector_<SpatialVec> F(m.matter.getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
    F[m.carrier.getMobilizedBodyIndex()] = applied(r.carrier, Mat33(1), r.gravity);
    for (size_t i = 0; i < r.loads.size(); ++i)
        F[m.loads[i].getMobilizedBodyIndex()] = applied(r.loads[i].body, ~r.loads[i].C, r.gravity);
    return F;
}

Solution solve(const Request& r, const std::vector<bool>& released) {
    Built m;
    State s = build(m, r, released);
    set_velocities(m, s, r, released);
    // check the velocities Simbody sees against the request's
    const std::vector<size_t> misfit = velocity_misfits(m, s, r, released);
    if (!misfit.empty())
        throw Unsupported("loads[" + std::to_string(misfit[0]) + "]: relative velocity not in the joint's free directions");
    // forces
    m.discrete.setAllBodyForces(s, body_forces(m, r));
    m.system.realize(s, Stage::Acceleration);

    Solution out;
    out.mobilizer = m.mobilizer;
    Vector_<SpatialVec> reac;
    m.matter.calcMobilizerReactionForces(s, reac);
    for (size_t i = 0; i < r.loads.size(); ++i)
        out.reaction.push_back(released[i] ? SpatialVec(Vec3(0), Vec3(0)) : reac[m.loads[i].getMobilizedBodyIndex()]);

    auto record = [&](const MobilizedBody& mb, const BodyIn& b, const Mat33& C) {
        const Vec3 lin = C * mb.getBodyOriginAcceleration(s);
        const Vec3 ang = C * mb.getBodyAngularAcceleration(s);
        out.lin.push_back(lin);
        out.ang.push_back(ang);
        Vec3 la, aa;
        free_accelerations(b, ~C, r.gravity, la, aa);
        const Vec3 dl = la - lin, da = aa - ang;
        out.dz.push_back(0.5 * (b.mass * dot(dl, dl) + dot(da, b.inertia * da)));
    };
    record(m.carrier, r.carrier, Mat33(1));
    for (size_t i = 0; i < r.loads.size(); ++i) record(m.loads[i], r.loads[i].body, r.loads[i].C);

    // relative pole accelerations (physics.md §6), carrier axes
    const Vec3 w0 = r.carrier.omega, dw0 = m.carrier.getBodyAngularAcceleration(s);
    for (size_t i = 0; i < r.loads.size(); ++i) {
        const LoadIn& l = r.loads[i];
        const Vec3 aS = m.loads[i].findStationAccelerationInGround(s, l.joint.pole_load);
        const Vec3 aP = m.carrier.findStationAccelerationInGround(s, l.joint.pole_carrier);
        const Vec3 wi = ~l.C * l.body.omega;
        out.rel_lin.push_back(aS - aP - 2 * cross(w0, l.joint.v_rel));
        out.rel_ang.push_back(m.loads[i].getBodyAngularAcceleration(s) - dw0 + cross(wi, w0));
    }
    return out;
}

// ---- output --------------------------------------------------------------

double sum(const std::vector<double>& v) {
    double t = 0;
    for (double x : v) t += x;
    return t;
}

// S = Σ_b ½(m V̇² + ω̇ᵀIω̇) + ω̇·(ω × Iω), own axes (physics.md §6).
double energy(const Request& r, const Solution& s) {
    double S = 0;
    for (size_t b = 0; b <= r.loads.size(); ++b) {
        const BodyIn& body = b == 0 ? r.carrier : r.loads[b - 1].body;
        const Vec3 &V = s.lin[b], &W = s.ang[b];
        S += 0.5 * (body.mass * dot(V, V) + dot(W, body.inertia * W)) +
             dot(W, cross(body.omega, body.inertia * body.omega));
    }
    return S;
}

json_t* accelerations_json(const Request& r, const Solution& s) {
    json_t* acc = json_object();
    json_t* c = json_object();
    json_object_set_new(c, "linear", jvec(s.lin[0]));
    json_object_set_new(c, "angular", jvec(s.ang[0]));
    json_object_set_new(acc, "carrier", c);
    json_t* loads = json_array();
    for (size_t i = 0; i < r.loads.size(); ++i) {
        json_t* l = json_object();
        json_object_set_new(l, "name", json_string(r.loads[i].body.name.c_str()));
        json_object_set_new(l, "linear", jvec(s.lin[i + 1]));
        json_object_set_new(l, "angular", jvec(s.ang[i + 1]));
        json_array_append_new(loads, l);
    }
    json_object_set_new(acc, "loads", loads);
    return acc;
}

json_t* joints_json(const Request& r, const Solution& s, const std::vector<bool>& skip) {
    json_t* joints = json_array();
    for (size_t i = 0; i < r.loads.size(); ++i) {
        if (skip[i]) continue;
        json_t* j = json_object();
        json_object_set_new(j, "load", json_string(r.loads[i].body.name.c_str()));
        json_object_set_new(j, "type", json_string(r.loads[i].joint.type.c_str()));
        json_object_set_new(j, "force", jvec(s.reaction[i][1]));
        json_object_set_new(j, "moment", jvec(s.reaction[i][0]));
        json_object_set_new(j, "simbody_mobilizer", json_string(s.mobilizer[i].c_str()));
        json_array_append_new(joints, j);
    }
    return joints;
}

json_t* least_constraint_json(const Request& r, const Solution& s) {
    json_t* lc = json_object();
    json_object_set_new(lc, "min_delta_z", json_real(sum(s.dz)));
    json_t* by = json_object();
    json_object_set_new(by, r.carrier.name.c_str(), json_real(s.dz[0]));
    for (size_t i = 0; i < r.loads.size(); ++i)
        json_object_set_new(by, r.loads[i].body.name.c_str(), json_real(s.dz[i + 1]));
    json_object_set_new(lc, "by_body", by);
    return lc;
}

int emit(json_t* doc) {
    char* text = json_dumps(doc, JSON_INDENT(1) | JSON_REAL_PRECISION(17));
    std::puts(text);
    std::free(text);
    json_decref(doc);
    return 0;
}

int skipped(const std::string& reason) {
    json_t* doc = json_object();
    json_object_set_new(doc, "status", json_string("skipped"));
    json_object_set_new(doc, "reason", json_string(reason.c_str()));
    return emit(doc);
}

int run(const json_t* doc) {
    const Request r = parse_request(doc);
    for (size_t i = 0; i < r.loads.size(); ++i)
        if (r.loads[i].joint.friction)
            return skipped("loads[" + std::to_string(i) + "] has Coulomb friction: an iterated active "
                           "force with stick/slip rules (physics.md §4); Simbody's mobilizers are ideal, "
                           "so there is no counterpart");

    const std::vector<bool> none(r.loads.size(), false);
    const Solution before = solve(r, none);
    json_t* out = json_object();
    json_object_set_new(out, "status", json_string("ok"));
    int major = 0, minor = 0, build = 0;
    SimTK_version_simbody(&major, &minor, &build);
    const std::string peer = "simbody " + std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(build);
    json_object_set_new(out, "peer", json_string(peer.c_str()));
    json_object_set_new(out, "joints", joints_json(r, before, none));
    json_object_set_new(out, "accelerations", accelerations_json(r, before));
    json_object_set_new(out, "least_constraint", least_constraint_json(r, before));
    if (r.release) {
        const Solution after = solve(r, r.released);
        json_t* sep = json_object();
        json_t* names = json_array();
        for (size_t i = 0; i < r.loads.size(); ++i)
            if (r.released[i]) json_array_append_new(names, json_string(r.loads[i].body.name.c_str()));
        json_object_set_new(sep, "released", names);
        json_object_set_new(sep, "accelerations_after", accelerations_json(r, after));
        json_object_set_new(sep, "joints_after", joints_json(r, after, r.released));
        double ds = 0;
        for (size_t b = 0; b <= r.loads.size(); ++b) {
            const BodyIn& body = b == 0 ? r.carrier : r.loads[b - 1].body;
            const Vec3 dl = after.lin[b] - before.lin[b], da = after.ang[b] - before.ang[b];
            ds += 0.5 * (body.mass * dot(dl, dl) + dot(da, body.inertia * da));
        }
        json_object_set_new(sep, "delta_s", json_real(ds));
        json_object_set_new(sep, "energy_before", json_real(energy(r, before)));
        json_object_set_new(sep, "energy_after", json_real(energy(r, after)));
        json_object_set_new(sep, "min_delta_z_before", json_real(sum(before.dz)));
        json_object_set_new(sep, "min_delta_z_after", json_real(sum(after.dz)));
        json_t* rel = json_array();
        for (size_t i = 0; i < r.loads.size(); ++i) {
            if (!r.released[i]) continue;
            json_t* e = json_object();
            json_object_set_new(e, "load", json_string(r.loads[i].body.name.c_str()));
            json_object_set_new(e, "linear", jvec(after.rel_lin[i]));
            json_object_set_new(e, "angular", jvec(after.rel_ang[i]));
            json_array_append_new(rel, e);
        }
        json_object_set_new(sep, "relative_pole_accelerations", rel);
        json_object_set_new(out, "separation", sep);
    }
    return emit(out);
}

// ---- timing (--time K) ---------------------------------------------------------

double thread_cpu_seconds() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// What a Simbody user pays per instant for this system, in seconds: the model
// is built and its topology realized once; each repetition sets the state's
// velocities (updU) and the applied forces (the DiscreteForces element), then
// realize(Stage::Acceleration) and calcMobilizerReactionForces. q does not
// change, so Position-stage results stay cached (positions = false); with
// positions = true each repetition also sets q (updQ), which invalidates them.
// K repetitions in min(11, K) batches, after one untimed batch; the medians
// over batches of the wall-clock and of the thread's CPU seconds per
// repetition. Every reaction is summed into checksum.
struct Timing {
    double wall = 0, cpu = 0;  // medians over batches, seconds per repetition
    int batches = 0;
    double checksum = 0;       // sum over the timed repetitions
};

Timing time_solves(Built& m, State& s, const Vector& q, const Vector& u, const Vector_<SpatialVec>& F,
                   long K, bool positions) {
    Vector_<SpatialVec> reac;
    auto once = [&]() {
        if (positions) s.updQ() = q;
        s.updU() = u;
        m.discrete.setAllBodyForces(s, F);
        m.system.realize(s, Stage::Acceleration);
        m.matter.calcMobilizerReactionForces(s, reac);
        double c = 0;
        for (int b = 0; b < reac.size(); ++b) c += reac[b][0].sum() + reac[b][1].sum();
        return c;
    };
    Timing t;
    t.batches = int(std::min<long>(11, K));
    const long base = K / t.batches, extra = K % t.batches;
    for (long k = 0; k < base; ++k) once();  // warm-up, not timed
    std::vector<double> wall, cpu;
    for (int b = 0; b < t.batches; ++b) {
        const long n = base + (b < extra ? 1 : 0);
        const double c0 = thread_cpu_seconds();
        const auto t0 = std::chrono::steady_clock::now();
        for (long k = 0; k < n; ++k) t.checksum += once();
        const std::chrono::duration<double> dt = std::chrono::steady_clock::now() - t0;
        cpu.push_back((thread_cpu_seconds() - c0) / double(n));
        wall.push_back(dt.count() / double(n));
    }
    t.wall = median(wall);
    t.cpu = median(cpu);
    return t;
}

void put_number(const char* key, double v, int digits = 6) {
    if (std::isfinite(v)) std::printf(", \"%s\": %.*g", key, digits, v);
    else std::printf(", \"%s\": null", key);
}

// --time K: one JSON line {"loads", "seconds_per_solve", "repetitions", ...}.
// Friction is ignored (timed as the ideal joint) and so is options.release (the
// attached system is timed). A load whose relative velocity is not in its
// joint's free directions — the comparison skips such a case — is timed with
// the u Simbody fits (its projection) and counted in "skipped". Inertias that
// fail Simbody's physical check (triangle inequality of the moments, product
// bounds) are replaced (see rigid) and counted in "unphysical_inertias".
int run_timing(const json_t* doc, long K) {
    const Request r = parse_request(doc);
    const std::vector<bool> attached(r.loads.size(), false);
    size_t unphysical = physical_inertia(r.carrier) ? 0 : 1;
    for (const LoadIn& l : r.loads) unphysical += physical_inertia(l.body) ? 0 : 1;
    Built m;
    m.check_inertia = false;
    State s = build(m, r, attached);
    set_velocities(m, s, r, attached);
    const size_t skipped_loads = velocity_misfits(m, s, r, attached).size();
    const Vector q = s.getQ(), u = s.getU();
    const Vector_<SpatialVec> F = body_forces(m, r);
    const Timing t = time_solves(m, s, q, u, F, K, false);
    const Timing tq = time_solves(m, s, q, u, F, K, true);
    std::printf("{\"loads\": %zu", r.loads.size());
    put_number("seconds_per_solve", t.wall);
    std::printf(", \"repetitions\": %ld, \"batches\": %d, \"skipped\": %zu, \"unphysical_inertias\": %zu", K,
                t.batches, skipped_loads, unphysical);
    put_number("checksum", t.checksum / double(K), 17);
    put_number("cpu_seconds_per_solve", t.cpu);
    put_number("seconds_per_solve_with_positions", tq.wall);
    put_number("cpu_seconds_per_solve_with_positions", tq.cpu);
    std::printf(", \"mobilities\": %d, \"bodies\": %d}\n", s.getNU(), m.matter.getNumBodies());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    long K = 0;
    if (argc == 4 && std::strcmp(argv[1], "--time") == 0) {
        char* end = nullptr;
        K = std::strtol(argv[2], &end, 10);
        if (!*argv[2] || *end || K < 1) {
            std::fprintf(stderr, "%s: --time K: K must be a positive integer\n", argv[0]);
            return 2;
        }
    } else if (argc != 2) {
        std::fprintf(stderr, "usage: %s FILE|-\n       %s --time K FILE|-\n", argv[0], argv[0]);
        return 2;
    }
    const char* file = argv[argc - 1];
    json_error_t err;
    json_t* doc = std::strcmp(file, "-") == 0 ? json_loadf(stdin, JSON_REJECT_DUPLICATES, &err)
                                              : json_load_file(file, JSON_REJECT_DUPLICATES, &err);
    if (!doc) {
        std::fprintf(stderr, "%s:%d:%d: %s\n", file, err.line, err.column, err.text);
        return 2;
    }
    int rc;
    try {
        rc = K ? run_timing(doc, K) : run(doc);
    } catch (const Unsupported& e) {
        rc = skipped(e.what());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", file, e.what());
        rc = 2;
    }
    json_decref(doc);
    return rc;
}
