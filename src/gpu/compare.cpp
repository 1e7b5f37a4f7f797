// compare() and the CPU/float64 references of the engine's operations. No Vulkan here.
#include <quatvk/compare.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace quatvk {

namespace {

// Spacing of float at |x| (the ULP there); at 0 the smallest subnormal.
double float_ulp(double x) {
    float f = static_cast<float>(std::fabs(x));
    if (!std::isfinite(f)) return std::numeric_limits<double>::infinity();
    float next = std::nextafter(f, std::numeric_limits<float>::infinity());
    return static_cast<double>(next) - static_cast<double>(f);
}

bool finite4(const glm::dvec4& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

// Bucket of a ULP measure: 0, 1, 2, 3–4, 5–8, 9–16, > 16 (NaN: the last).
std::size_t ulp_bucket(double ulp) {
    if (ulp == 0) return 0;
    const double edges[] = {1, 2, 4, 8, 16};
    for (std::size_t b = 0; b < 5; ++b)
        if (ulp <= edges[b]) return b + 1;
    return 6;
}

class Accumulator {
public:
    explicit Accumulator(std::size_t n) { errors_.reserve(n); report_.count = n; }
    void add(std::size_t i, double error, double ulp) {
        add_error(i, error);
        report_.max_ulp = std::max(report_.max_ulp, ulp);
        ++report_.ulp_histogram[ulp_bucket(ulp)];
    }
    void add_error(std::size_t i, double error) {  // no ULP measure: the histogram stays empty
        if (std::isnan(error)) error = std::numeric_limits<double>::infinity();
        if (!std::isfinite(error)) ++report_.non_finite;
        errors_.push_back(error);
        if (error > report_.max_error) {
            report_.max_error = error;
            report_.worst_index = i;
        }
    }
    void norm_error(double e) { report_.max_norm_error = std::max(report_.max_norm_error, e); }
    CompareReport finish() {
        if (!errors_.empty()) {
            std::size_t k = static_cast<std::size_t>(std::ceil(0.999 * static_cast<double>(errors_.size()))) - 1;
            k = std::min(k, errors_.size() - 1);
            std::nth_element(errors_.begin(), errors_.begin() + static_cast<std::ptrdiff_t>(k), errors_.end());
            report_.p999_error = errors_[k];
        }
        return report_;
    }

private:
    std::vector<double> errors_;
    CompareReport report_;
};

// Rotation angle between g and r (both normalized, signs aligned), and the ULP difference.
void quat_error(const glm::dvec4& g, const glm::dvec4& r, double& angle, double& ulp, double& norm_err) {
    if (!finite4(g)) {
        angle = finite4(r) ? std::numeric_limits<double>::infinity() : 0.0;
        ulp = angle;
        norm_err = angle;
        return;
    }
    const double ng = glm::length(g), nr = glm::length(r);
    norm_err = std::fabs(ng - nr);
    const double sign = glm::dot(g, r) < 0 ? -1.0 : 1.0;
    ulp = 0;
    for (int c = 0; c < 4; ++c) ulp = std::max(ulp, std::fabs(g[c] - sign * r[c]) / float_ulp(r[c]));
    if (nr < 1e-12 || ng < 1e-12) {  // a zero result (lerp of opposite quaternions at ½)
        angle = glm::length(g - sign * r);
        return;
    }
    const glm::dvec4 a = g / ng, b = sign * r / nr;
    angle = 4.0 * std::atan2(glm::length(a - b), glm::length(a + b));
}

glm::dvec4 as4(const glm::quat& q) { return {q.x, q.y, q.z, q.w}; }
glm::dvec4 as4(const glm::dquat& q) { return {q.x, q.y, q.z, q.w}; }

template <class Ref> CompareReport compare_quats(std::span<const glm::quat> gpu, std::span<const Ref> ref,
                                                 std::span<const glm::dquat> alt) {
    if (gpu.size() != ref.size() || (!alt.empty() && alt.size() != ref.size()))
        throw InvalidInput("compare: sizes differ");
    Accumulator acc(gpu.size());
    for (std::size_t i = 0; i < gpu.size(); ++i) {
        double angle, ulp, ne;
        quat_error(as4(gpu[i]), as4(ref[i]), angle, ulp, ne);
        if (!alt.empty()) {
            double a2, u2, n2;
            quat_error(as4(gpu[i]), as4(alt[i]), a2, u2, n2);
            if (a2 < angle) {
                angle = a2;
                ulp = u2;
                ne = n2;
            }
        }
        acc.add(i, angle, ulp);
        acc.norm_error(ne);
    }
    return acc.finish();
}

template <class Ref> CompareReport compare_raw(std::span<const glm::quat> gpu, std::span<const Ref> ref) {
    if (gpu.size() != ref.size()) throw InvalidInput("compare: sizes differ");
    Accumulator acc(gpu.size());
    for (std::size_t i = 0; i < gpu.size(); ++i) {
        glm::dvec4 g = as4(gpu[i]), r = as4(ref[i]);
        double err = 0, ulp = 0;
        for (int c = 0; c < 4; ++c) {
            double d = std::fabs(g[c] - r[c]);
            if (std::isnan(d)) d = std::numeric_limits<double>::infinity();
            err = std::max(err, d);
            ulp = std::max(ulp, d / float_ulp(r[c]));
        }
        acc.add(i, err, ulp);
        acc.norm_error(std::fabs(glm::length(g) - glm::length(r)));
    }
    return acc.finish();
}

template <class V> CompareReport compare_points(std::span<const glm::vec3> gpu, std::span<const V> ref) {
    if (gpu.size() != ref.size()) throw InvalidInput("compare: sizes differ");
    Accumulator acc(gpu.size());
    for (std::size_t i = 0; i < gpu.size(); ++i) {
        glm::dvec3 g(gpu[i]), r(ref[i]);
        double ulp = 0;
        for (int c = 0; c < 3; ++c) ulp = std::max(ulp, std::fabs(g[c] - r[c]) / float_ulp(r[c]));
        acc.add(i, glm::length(g - r), ulp);
    }
    return acc.finish();
}

template <class M> CompareReport compare_matrices(std::span<const Mat3x4> gpu, std::span<const M> ref) {
    if (gpu.size() != ref.size()) throw InvalidInput("compare: sizes differ");
    Accumulator acc(gpu.size());
    for (std::size_t i = 0; i < gpu.size(); ++i) {
        double err = 0, ulp = 0;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) {
                double g = gpu[i].rows[r][c], x = ref[i].rows[r][c];
                double d = std::fabs(g - x);
                if (std::isnan(d)) d = std::numeric_limits<double>::infinity();
                err = std::max(err, d);
                ulp = std::max(ulp, d / float_ulp(x));
            }
        acc.add(i, err, ulp);
    }
    return acc.finish();
}

}  // namespace

const std::array<const char*, CompareReport::ulp_buckets>& CompareReport::ulp_bucket_names() {
    static const std::array<const char*, ulp_buckets> names = {"0", "1", "2", "3-4", "5-8", "9-16", ">16"};
    return names;
}

CompareReport compare_errors(std::span<const double> errors) {
    Accumulator acc(errors.size());
    for (std::size_t i = 0; i < errors.size(); ++i) acc.add_error(i, errors[i]);
    return acc.finish();
}

std::string CompareReport::summary() const {
    char buf[256];
    std::snprintf(buf, sizeof buf, "max %.3g (index %zu), p99.9 %.3g, max %.0f ULP%s", max_error, worst_index,
                  p999_error, max_ulp, non_finite ? " (some results not finite)" : "");
    return buf;
}

CompareReport compare(std::span<const glm::quat> gpu, std::span<const glm::quat> ref) {
    return compare_quats<glm::quat>(gpu, ref, {});
}
CompareReport compare(std::span<const glm::quat> gpu, std::span<const glm::dquat> ref) {
    return compare_quats<glm::dquat>(gpu, ref, {});
}
CompareReport compare(std::span<const glm::quat> gpu, std::span<const glm::dquat> ref,
                      std::span<const glm::dquat> alternative) {
    return compare_quats<glm::dquat>(gpu, ref, alternative);
}
CompareReport compare_components(std::span<const glm::quat> gpu, std::span<const glm::dquat> ref) {
    return compare_raw<glm::dquat>(gpu, ref);
}
CompareReport compare_components(std::span<const glm::quat> gpu, std::span<const glm::quat> ref) {
    return compare_raw<glm::quat>(gpu, ref);
}
CompareReport compare(std::span<const glm::vec3> gpu, std::span<const glm::vec3> ref) {
    return compare_points<glm::vec3>(gpu, ref);
}
CompareReport compare(std::span<const glm::vec3> gpu, std::span<const glm::dvec3> ref) {
    return compare_points<glm::dvec3>(gpu, ref);
}
CompareReport compare(std::span<const Mat3x4> gpu, std::span<const Mat3x4> ref) {
    return compare_matrices<Mat3x4>(gpu, ref);
}
CompareReport compare(std::span<const Mat3x4> gpu, std::span<const Mat3x4d> ref) {
    return compare_matrices<Mat3x4d>(gpu, ref);
}

// ---------------------------------------------------------------------------------------------
// References
// ---------------------------------------------------------------------------------------------
namespace {

template <class T> Quat<T> widen(const glm::quat& q) {
    return Quat<T>(static_cast<T>(q.w), static_cast<T>(q.x), static_cast<T>(q.y), static_cast<T>(q.z));
}

template <class T> Quat<T> interpolate_one(GpuMode mode, const Quat<T>& a, const Quat<T>& b, T t) {
    switch (mode) {
        case GpuMode::lerp: return quatvk::lerp(a, b, t);
        case GpuMode::nlerp: return quatvk::nlerp(a, b, t);
        case GpuMode::matrix_power: {
            Mat3<T> m = quatvk::matrix_power(matrix_from_quat(a), matrix_from_quat(b), t);
            return quat_from_matrix(m);
        }
        default: return quatvk::slerp(a, b, t);
    }
}

template <class T> Mat3x4d rigid(const Quat<T>& q, const Vec3<T>& tr) {
    Mat3<T> m = matrix_from_quat(q);
    Mat3x4d out;
    for (int r = 0; r < 3; ++r) out.rows[r] = glm::dvec4(m[0][r], m[1][r], m[2][r], tr[r]);
    return out;
}

// The interpolation along the arc from a through s·b (s = ±1), in double, without the
// shortest-path rule: the two answers where |a·b| ≈ 0 makes both arcs equally short.
glm::dquat along_arc(GpuMode mode, glm::dquat a, glm::dquat b, double s, double t) {
    a = normalized(a);
    b = s * normalized(b);
    if (mode == GpuMode::nlerp) return normalized((1 - t) * a + t * b);
    double omega = std::acos(std::clamp(dot(a, b), -1.0, 1.0));
    double sn = std::sin(omega);
    return normalized((std::sin((1 - t) * omega) / sn) * a + (std::sin(t * omega) / sn) * b);
}

void require(std::size_t got, std::size_t n) {
    if (got != n) throw InvalidInput("reference: sizes differ");
}

}  // namespace

void cpu_interpolate(GpuMode mode, std::span<const glm::quat> a, std::span<const glm::quat> b,
                     std::span<const float> t, std::span<glm::quat> out) {
    require(b.size(), a.size());
    require(t.size(), a.size());
    require(out.size(), a.size());
    for (std::size_t i = 0; i < a.size(); ++i) out[i] = interpolate_one<float>(mode, a[i], b[i], t[i]);
}

void cpu_compose(std::span<const glm::quat> a, std::span<const glm::quat> b, std::span<glm::quat> out) {
    require(b.size(), a.size());
    require(out.size(), a.size());
    for (std::size_t i = 0; i < a.size(); ++i) out[i] = hamilton(a[i], b[i]);
}

void cpu_rotate(std::span<const glm::quat> q, std::span<const glm::vec3> p, std::span<glm::vec3> out) {
    require(p.size(), q.size());
    require(out.size(), q.size());
    for (std::size_t i = 0; i < q.size(); ++i) out[i] = quatvk::rotate(q[i], p[i]);
}

void cpu_to_matrix(std::span<const glm::quat> q, std::span<const glm::vec3> translation,
                   std::span<Mat3x4> out) {
    require(out.size(), q.size());
    if (!translation.empty()) require(translation.size(), q.size());
    for (std::size_t i = 0; i < q.size(); ++i) {
        glm::mat3 m = matrix_from_quat(q[i]);
        glm::vec3 tr = translation.empty() ? glm::vec3(0) : translation[i];
        for (int r = 0; r < 3; ++r) out[i].rows[r] = glm::vec4(m[0][r], m[1][r], m[2][r], tr[r]);
    }
}

namespace {
template <class T, class Out> void normalize_all(std::span<const glm::quat> q, std::span<Out> out,
                                                 std::span<NormalizeStatus> status) {
    require(out.size(), q.size());
    require(status.size(), q.size());
    for (std::size_t i = 0; i < q.size(); ++i) {
        Quat<T> v = widen<T>(q[i]);
        if (!is_finite(q[i])) {
            status[i] = NormalizeStatus::not_finite;
            out[i] = Out(1, 0, 0, 0);
        } else if (std::max({std::fabs(q[i].x), std::fabs(q[i].y), std::fabs(q[i].z), std::fabs(q[i].w)}) <
                   std::numeric_limits<float>::min()) {
            status[i] = NormalizeStatus::zero;
            out[i] = Out(1, 0, 0, 0);
        } else {
            // Scaled first so that huge finite inputs do not overflow |q|² in float.
            T m = std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z), std::fabs(v.w)});
            Quat<T> u(v.w / m, v.x / m, v.y / m, v.z / m);
            status[i] = NormalizeStatus::ok;
            out[i] = Out(normalized(u));
        }
    }
}
}  // namespace

void cpu_normalize(std::span<const glm::quat> q, std::span<glm::quat> out, std::span<NormalizeStatus> status) {
    normalize_all<float, glm::quat>(q, out, status);
}

void reference_interpolate(GpuMode mode, std::span<const glm::quat> a, std::span<const glm::quat> b,
                           std::span<const float> t, std::span<glm::dquat> out,
                           std::span<glm::dquat> alternative) {
    require(b.size(), a.size());
    require(t.size(), a.size());
    require(out.size(), a.size());
    if (!alternative.empty()) require(alternative.size(), a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        glm::dquat qa = widen<double>(a[i]), qb = widen<double>(b[i]);
        const double ti = static_cast<double>(t[i]);
        if (!alternative.empty() && mode != GpuMode::lerp && std::fabs(dot(normalized(qa), normalized(qb))) < 1e-5) {
            out[i] = along_arc(mode, qa, qb, 1.0, ti);
            alternative[i] = along_arc(mode, qa, qb, -1.0, ti);
            continue;
        }
        out[i] = interpolate_one<double>(mode, qa, qb, ti);
        if (!alternative.empty()) alternative[i] = out[i];
    }
}

void reference_compose(std::span<const glm::quat> a, std::span<const glm::quat> b, std::span<glm::dquat> out) {
    require(b.size(), a.size());
    require(out.size(), a.size());
    for (std::size_t i = 0; i < a.size(); ++i) out[i] = hamilton(widen<double>(a[i]), widen<double>(b[i]));
}

void reference_rotate(std::span<const glm::quat> q, std::span<const glm::vec3> p, std::span<glm::dvec3> out) {
    require(p.size(), q.size());
    require(out.size(), q.size());
    for (std::size_t i = 0; i < q.size(); ++i)
        out[i] = rotate_sandwich(widen<double>(q[i]), glm::dvec3(p[i]));
}

void reference_to_matrix(std::span<const glm::quat> q, std::span<const glm::vec3> translation,
                         std::span<Mat3x4d> out) {
    require(out.size(), q.size());
    if (!translation.empty()) require(translation.size(), q.size());
    for (std::size_t i = 0; i < q.size(); ++i)
        out[i] = rigid<double>(widen<double>(q[i]), translation.empty() ? glm::dvec3(0) : glm::dvec3(translation[i]));
}

void reference_normalize(std::span<const glm::quat> q, std::span<glm::dquat> out, std::span<NormalizeStatus> status) {
    normalize_all<double, glm::dquat>(q, out, status);
}

}  // namespace quatvk
