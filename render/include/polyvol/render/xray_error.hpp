// SPDX-License-Identifier: MIT
#pragma once
/// The paper's image-based error metric (Gibbs et al. 1997, section 4): x-ray images of the
/// full and of the decimated scene from the 16 viewpoints of a hemisphere, compared pixel
/// by pixel.
///
/// - Directions: the 12 vertices of an icosahedron and the 20 of its dual dodecahedron
///   (32 unit vectors, 16 opposite pairs); of each pair the one with y > 0 (ties: z > 0,
///   then x > 0). An x-ray image from the opposite side is the mirror image, so it is not
///   rendered.
/// - Images: orthographic, square, the scene's bounding sphere fitted (orbit_camera at
///   zoom 1), one per ramp at each view (ramps rendered in one pass).
/// - Normalisation: per pair, the largest value of its reference image (1 when it is all
///   black), so each pair's grey runs 0..1 as in the paper's comparison ("gray level scaled
///   from 0 to 1.0"), whatever a view's path lengths; fixed when the reference is rendered. A
///   decimated image is divided by the same number and not clamped, so every level of a sweep
///   is measured on one scale and a decimated pixel brighter than the reference's brightest
///   still counts in full.
/// - Per pair (view, ramp): MSE = mean over the pixels that are not black (value 0) in both
///   images of (reference - decimated)^2, grey in 0..1; a pair with no such pixel has MSE 0.
///   The view's error is sqrt(MSE); PSNR = 10 log10(1 / MSE) (infinite when MSE = 0); SSIM
///   is the mean over the same pixels of the SSIM map (Wang et al. 2004: 11 x 11 Gaussian
///   window, sigma 1.5, K1 = 0.01, K2 = 0.03, peak 1; 1 when there is no such pixel).
/// - Global error: sqrt(mean of the MSE of all pairs); with the paper's 16 views and two
///   ramps that is 32 pairs.
#include <cstdint>
#include <span>
#include <string>
#include <limits>
#include <vector>

#include <glm/vec3.hpp>

#include "polyvol/mesh/grid.hpp"
#include "polyvol/render/image.hpp"
#include "polyvol/render/renderer.hpp"

namespace polyvol {

inline constexpr int max_error_views = 16;

/// The 16 hemisphere view directions (unit vectors from the scene's centre towards the eye),
/// the icosahedron's 6 first, then the dodecahedron's 10.
std::vector<glm::dvec3> hemisphere_view_directions();

/// The orthographic camera of the metric looking from `direction` (towards the eye, any
/// length > 0) at the box's centre, size x size pixels.
Camera error_view_camera(const Bounds& bounds, const glm::dvec3& direction, int size);

/// One image pair compared.
struct ImagePairError {
    double mse = 0.0;          ///< over the observed pixels; 0 when there is none
    std::size_t observed = 0;  ///< pixels not black in both
    double error() const;      ///< sqrt(mse)
    double psnr() const;       ///< 10 log10(1 / mse); +inf when mse == 0
    double ssim = 1.0;         ///< mean SSIM over the observed pixels
};

/// Compares two x-ray images of one size, both divided by `normalisation` (> 0).
/// Throws polyvol::Error when the sizes differ or the normalisation is not positive.
/// `ssim` false leaves ImagePairError::ssim at 1 (a search that ranks by MSE alone).
ImagePairError compare_xray(const XrayImage& reference, const XrayImage& test, double normalisation,
                            bool ssim = true);

/// The SSIM map (Wang et al. 2004, see above) of two grey images of width x height in 0..1
/// (row-major), one value per pixel; the Gaussian window is truncated at the image edges
/// and renormalised there.
std::vector<double> ssim_map(std::span<const float> a, std::span<const float> b, int width, int height);

struct XrayErrorOptions {
    /// One ramp per image of a view (1..Renderer::max_xray_ramps); names for reports.
    std::vector<XrayRamp> ramps;
    std::vector<std::string> ramp_names;
    int size = 500;
    int views = max_error_views;  ///< the first `views` of hemisphere_view_directions()
    /// When not empty, these directions (towards the eye) instead of the hemisphere's.
    std::vector<glm::dvec3> directions;
    RenderOptions render;          ///< x-ray ignores colour options; overlap rule etc. apply
    /// false: pairs are compared by MSE only, ViewError's ssim left at 1.
    bool ssim = true;
    /// > 0: the constructor keeps the views in the reference renderer (keep_views, up to this
    /// many bytes) and renders the reference from them.
    std::size_t keep_view_bytes = 0;
};

struct ViewError {
    glm::dvec3 direction{0.0};
    std::size_t ramp = 0;
    ImagePairError pair;
};

struct XrayError {
    double error = 0.0;           ///< sqrt(mean MSE over all pairs)
    double max_view_error = 0.0;  ///< the largest sqrt(MSE) of one pair
    std::vector<ViewError> views; ///< view-major: view 0 ramp 0, view 0 ramp 1, ...
    double render_seconds = 0.0;  ///< the decimated images
    double compare_seconds = 0.0;
    /// false: measure() stopped once the error was known to be at least its `give_up_at`;
    /// `error` is then the bound the views rendered so far give (below the whole error), and
    /// `views` holds those views only.
    bool complete = true;
};

/// The metric against one reference. The constructor renders the reference images with the
/// renderer's current face masks (normally all active); measure() renders the same views
/// with a renderer (the same one with decimation masks set, or another scene's) and
/// compares. Neither renderer is kept.
class XrayErrorMetric {
public:
    /// Throws polyvol::Error for no ramp or more than the renderer takes, names that do not
    /// match the ramps, a size below 1 or views outside 1..16.
    XrayErrorMetric(Renderer& reference, const Bounds& bounds, XrayErrorOptions options);

    /// `images`, when given, receives the test images (view-major, as XrayError::views);
    /// otherwise they go to a buffer of this object's, reused from call to call (new image
    /// memory each time would cost a fifth of the rendering in page faults).
    /// `give_up_at`: once the views rendered show the error is at least this, stop there
    /// (XrayError::complete false). The error is sqrt(mean MSE) of non-negative terms, so the
    /// sum so far bounds it from below: a search for the least error gives up on a candidate
    /// that cannot win without changing what wins.
    XrayError measure(Renderer& test, std::vector<XrayImage>* images = nullptr,
                      double give_up_at = std::numeric_limits<double>::infinity());

    /// Keeps the metric's views in `test` (Renderer::keep_views, up to `max_bytes`): measure()
    /// on that renderer then walks the kept fragments of the faces its masks draw instead of
    /// rendering each view afresh, with the same images. For many measures of one scene under
    /// different masks. Returns the views kept.
    std::size_t keep_views(Renderer& test, std::size_t max_bytes);
    /// Whether measure(test) walks views kept in `test` (no keep_views on it since).
    bool views_kept_in(const Renderer& test) const;

    const XrayErrorOptions& options() const { return options_; }
    const std::vector<glm::dvec3>& directions() const { return directions_; }
    /// view-major: view v ramp r at v * ramps + r.
    const std::vector<XrayImage>& reference() const { return reference_; }
    /// Per pair, view-major as reference().
    const std::vector<double>& normalisation() const { return normalisation_; }
    double reference_seconds() const { return reference_seconds_; }

private:
    double render_all(Renderer& renderer, std::vector<XrayImage>& out) const;

    Bounds bounds_;
    XrayErrorOptions options_;
    std::vector<glm::dvec3> directions_;
    std::vector<XrayImage> reference_;
    std::vector<double> normalisation_;
    double reference_seconds_ = 0.0;
    std::vector<XrayImage> scratch_;
    const Renderer* kept_in_ = nullptr;  // keep_views' renderer, while its kept_views_id() is kept_id_
    std::uint64_t kept_id_ = 0;
};

/// The difference image of a pair for viewing: |reference - test| / normalisation, scaled
/// by `gain` and clamped to 1 (a grey XrayImage to write with write_xray(..., 1.0)).
XrayImage difference_image(const XrayImage& reference, const XrayImage& test, double normalisation,
                           double gain = 1.0);

}  // namespace polyvol
