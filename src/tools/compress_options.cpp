// --compress [--error E] [--shell D] [--unit U] [--rate HZ]: compact keys for `build`, `crowd`,
// `render` and `view` (commands.hpp).
#include "tools/commands.hpp"

#include <quatvk/anim_build.hpp>
#include <quatvk/gltf.hpp>

#include <cmath>
#include <cstdlib>

namespace quatvk::tools {

// --compress's bound and shell in the asset's units: given, or the defaults (0.01 cm, 3 cm) over
// the file's unit (glTF and FBX are meters after import; other formats need --unit).
anim::CompressOptions compress_options(const gltf::Asset& asset, double error, double shell, double unit, double rate) {
    anim::CompressOptions c;
    c.enabled = true;
    c.rate = rate;
    if (unit < 0 || (unit != 0 && !std::isfinite(unit))) throw UsageError("--unit must be a finite number of meters > 0");
    const bool meters = asset.format == "glTF" || asset.format.find("FBX") != std::string::npos;
    if (unit == 0 && !meters && (error == 0 || shell == 0))
        throw UsageError(asset.path + ": a " + asset.format +
                         " file has no unit; give --unit (meters per unit; CMU BVH: 0.0564) or both --error and --shell");
    const double u = unit != 0 ? unit : 1.0;
    c.error = error != 0 ? error : 1e-4 / u;
    c.shell = shell != 0 ? shell : 0.03 / u;
    if (!(std::isfinite(c.error) && c.error > 0)) throw UsageError("--error must be finite and > 0");
    if (!(std::isfinite(c.shell) && c.shell > 0)) throw UsageError("--shell must be finite and > 0");
    if (!(std::isfinite(c.rate) && c.rate > 0 && c.rate <= 10000)) throw UsageError("--rate must be in (0, 10000] Hz");
    return c;
}

anim::BuildOptions keys_of(const gltf::Asset& asset, bool compress, double error, double shell, double unit, double rate) {
    anim::BuildOptions o;
    if (!compress && (error != 0 || shell != 0 || unit != 0)) throw UsageError("--error, --shell and --unit go with --compress");
    if (compress) o.compress = compress_options(asset, error, shell, unit, rate);
    return o;
}

void add_compress_options(CLI::App* cmd, bool& compress, double& error, double& shell, double& unit, double& rate) {
    // A given value is finite and > 0 (0, the default, then means "not given").
    const CLI::Validator positive(
        [](std::string& text) {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            return end != text.c_str() && *end == 0 && std::isfinite(v) && v > 0 ? std::string()
                                                                                  : "must be a finite number > 0, got '" + text + "'";
        },
        "> 0");
    cmd->add_flag("--compress", compress,
                  "compact keys (anim::CompressOptions): a bit count per track and segment, within a virtual-vertex error");
    cmd->add_option("--error", error, "with --compress: max virtual-vertex error in the file's units (default 0.01 cm)")->check(positive);
    cmd->add_option("--shell", shell, "with --compress: virtual-vertex distance from each joint in the file's units (default 3 cm)")
        ->check(positive);
    cmd->add_option("--unit", unit, "with --compress: meters per unit of the file (BVH, .x, SMD, Collada need it; CMU: 0.0564)")
        ->check(positive);
    cmd->add_option("--rate", rate, "with --compress: resampling rate (Hz) of clips not uniformly sampled (default 30)")->check(positive);
}

}  // namespace quatvk::tools
