#pragma once
// The simulated workcell's renderer: images of a RenderScene
// (grasp/render/render_scene.hpp) through a calibrated Tsai camera (thesis
// §4.3), lit by point lights — the red LED ring light at the eye-in-hand
// camera (§3.1, §5.2.3) or the pose camera's two halogen lights (§3.1, §7.1) —
// and, for the laser scans of §5.3, the line laser's sheet of light.
//
// Camera. Every pixel's ray is the library's own back-projection,
// TsaiCamera::PixelRay (4-22, 4-23, then 4-10 … 4-14 and 4-8, 4-9 inverted),
// so a rendered image is exactly consistent with TsaiCamera::Project,
// radial distortion included: a point p_W renders at camera.Project(p_W).
// Pixel (x, y) = (column, row), centre at integer coordinates, as in
// grasp::camera. The optical centre is the ray origin (a pinhole: no depth of
// field, no vignetting, no motion blur).
//
// Shading (docs/render.md): Lambertian, linear, no gamma. The value of a
// sample seen at a surface of albedo ρ and geometric normal n (flat shading,
// turned towards the viewer) is
//   v = exposure · [ ρ ⊙ (ambient + Σ_lights V · I · max(0, n·l) / d²)
//                    + max(ρ, laser.albedo_floor) ⊙ laser.colour · E_laser ],
//   E_laser = laser.intensity · max(0, n·ω) / d_e · g(s),
// with V the point-light shadow test (RenderOptions::interleaved_shadow_radius_m), l the unit vector to a light at
// d, ω the unit vector to the laser emitter at d_e, s the signed distance to the
// laser plane and g the stripe's Gaussian profile of full width at half
// maximum w, g(s) = exp(−4 ln 2 s²/w²), averaged over the sample's footprint.
// The laser term needs the emitter visible from the point (the stripe breaks
// behind occluders, Figure 5-10) and the point inside the fan. Irradiances are
// in units of the image's full scale: an albedo-1 surface under irradiance 1
// at exposure 1 reads 255. The pixel is the mean of its samples (n × n per
// pixel), plus optional Gaussian noise, rounded and clamped to 0 … 255.
//
// Anti-aliasing. The stripe, the dots of a DotGridCard and the rings of a
// RingTarget are pre-filtered analytically with ray differentials (the
// sample's footprint on the surface, from the derivative of the Tsai
// back-projection), so they do not alias even at 1 sample per pixel; the
// edges of geometry (silhouettes) need samples_per_axis > 1.
//
// Randomness. Pixel noise needs a grasp::Rng: Render draws one 64-bit value
// from it per frame (only when pixel_noise_stddev > 0) and derives a
// stream per image row from it, so the same seed gives the same bytes
// whatever the number of threads.
//
// Threads. Render, Labels and CastRay are const and may run concurrently;
// SetMeshPose must not run concurrently with them.
//
//   grasp::Renderer renderer(scene);                                  // builds the BVH once
//   const auto lights = grasp::RingLight(camera);
//   grasp::Image image = renderer.Render(camera, lights);             // 8-bit R, G, B
//   grasp::LaserSheet laser{.X_WL = X_WL};
//   grasp::Image scan = renderer.Render(camera, lights, &laser);      // with the stripe
//   std::vector<std::int32_t> labels = renderer.Labels(camera);       // silhouettes
//   renderer.SetMeshPose(0, X_WM);                                    // the object moved
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "grasp/camera/tsai_camera.hpp"
#include "grasp/core/random.hpp"
#include "grasp/hardware/image.hpp"
#include "grasp/render/render_scene.hpp"

namespace grasp {

/// An isotropic point light: irradiance intensity · max(0, n·l) / d² at distance d [m] (full-scale units, see
/// the overview), so intensity is in full-scale · m².
struct PointLight {
  /// Position in the world. [m]
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
  /// Linear RGB intensity, each ≥ 0. [full scale · m²]
  Rgb intensity{0.01, 0.01, 0.01};
};

/// Total intensity of the default ring light: a grey (albedo 0.7) surface facing the camera 0.3 m away reads about
/// mid-grey (0.7 · (0.05 + 0.06 / 0.3²) · 255 ≈ 128), the black cloth (0.03) about 5 grey levels. [full scale · m²]
inline constexpr double kRingLightIntensity = 0.06;
/// Intensity of each default halogen light of the pose camera: a grey (0.7) surface facing a light 0.5 m away reads
/// about mid-grey. [full scale · m²]
inline constexpr double kHalogenIntensity = 0.16;

struct RingLightOptions {
  /// Radius of the LED ring around the optical axis (the custom ring light of Figure 3-1 around the lens). [m]
  double radius_m = 0.03;
  /// Point lights standing in for the thesis's 30 red LEDs (§3.1); each gets 1/leds of the intensity. [count]
  int leds = 4;
};

/// The eye-in-hand camera's ring light (§3.1, §5.2.3): `ring.leds` point lights evenly on a circle of ring.radius_m
/// about the optical axis, in the plane z_C = 0 through the optical centre, sharing `intensity` equally. The thesis's
/// LEDs are red; the default is neutral (white) so that the red targets and dots keep their contrast — pass a red
/// intensity to mimic the thesis's light. Throws InvalidArgumentError for a bad camera pose, a negative or
/// non-finite intensity, leds < 1 or radius_m < 0.
std::vector<PointLight> RingLight(const TsaiCamera& camera, const Rgb& intensity = Rgb::Constant(kRingLightIntensity),
                                  const RingLightOptions& ring = {});

/// The pose-evaluation camera's two computer-switched halogen lights (§3.1, §7.1), lighting the gripper and the
/// object from the top side and from the bottom, at the given world positions, each of `intensity` (slightly warm by
/// default). Throws InvalidArgumentError for non-finite positions or a negative intensity.
std::vector<PointLight> PoseCameraLights(const Eigen::Vector3d& top_light_W, const Eigen::Vector3d& bottom_light_W,
                                         const Rgb& intensity = Rgb(1.0, 0.93, 0.8) * kHalogenIntensity);

/// The line laser (§3.1, §5.3): a fan of light in the x–y plane of frame L (the convention of
/// grasp/hardware/laser.hpp), emitted from L's origin, spanning the directions within fan_half_angle_rad of
/// direction_L. The stripe's profile across the plane is a Gaussian of full width at half maximum line_width_m.
struct LaserSheet {
  /// Pose of the laser frame L in the world; the light plane is z_L = offset_m. [m]
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
  /// Central ray of the fan, a unit vector in L's x–y plane. []
  Eigen::Vector3d direction_L{1.0, 0.0, 0.0};
  /// Half the fan angle, in (0, π/2]. [rad]
  double fan_half_angle_rad = 0.5;
  /// Full width at half maximum of the stripe's Gaussian profile across the plane, > 0. [m]
  double line_width_m = 0.001;
  /// Shift of the plane (and of the emitter) along z_L, e.g. a per-frame jitter. [m]
  double offset_m = 0.0;
  /// Linear RGB colour of the light (the thesis's red laser). []
  Rgb colour{1.0, 0.0, 0.0};
  /// Peak irradiance at 1 m from the emitter, head-on (a fan spreads its power over a line, hence 1/d): 3.3 at
  /// 0.3 m, so the stripe saturates on grey objects and, with albedo_floor, reads R ≈ 255 on the black cloth
  /// 0.3 m away and R ≈ 120 at 0.45 m and 45° incidence. [full scale · m]
  double intensity = 1.0;
  /// The laser term uses max(albedo, albedo_floor) per channel: a stand-in for the sheen and speckle that make a
  /// laser stripe visible on black cloth (a purely Lambertian 3 % cloth would hide it); 0 = purely Lambertian. []
  double albedo_floor = 0.3;
};

/// Throws InvalidArgumentError naming the field ("laser.…") for a non-finite or non-rigid pose, a direction that is
/// not a unit vector in the x–y plane, a fan angle outside (0, π/2], a line width ≤ 0, a colour outside [0, 1], or a
/// negative intensity or albedo floor.
void ValidateLaserSheet(const LaserSheet& laser);

struct RenderOptions {
  /// Supersampling: samples_per_axis² samples per pixel on a regular grid, in 1 … 16 (anti-aliases silhouettes). []
  int samples_per_axis = 1;
  /// Ambient irradiance added to every surface (unshadowed), ≥ 0. [full scale]
  double ambient = 0.05;
  /// Whether point lights cast shadows. []
  bool shadows = true;
  /// Interleaved shadows (docs/render.md, "Shadows"): when 2 … 4 lights all lie within this distance of their
  /// centroid (the ring light's LEDs, 0.03 m from the lens), each sample traces a shadow ray to one of them only —
  /// light (k + row + sample index) mod lights for the k-th pixel of its packet of 8 — and takes each other light's
  /// visibility from the two pixels of its packet around it that traced that light, if they lie on the same surface
  /// and agree (from the one that does, at the packet's ends); it traces its own ray where they disagree (a shadow
  /// edge between them) or neither is on its surface. A shadow edge within 3 px of a packet's end can move by up to
  /// 3 px along the row, and a shadow of one light narrower than the spacing of its tracing pixels (4 px with 4
  /// lights) can fall between them unseen; where no pixel within 3 px is shadowed the image is the exact model's. 0 =
  /// a shadow ray per light and sample (the exact
  /// model). ≥ 0; the default keeps the pose camera's halogen lights (far apart) exact. [m]
  double interleaved_shadow_radius_m = 0.05;
  /// Standard deviation of the Gaussian noise added to every channel of every pixel, ≥ 0; > 0 needs an Rng.
  /// [grey levels]
  double pixel_noise_stddev = 0.0;
  /// Linear scale of every value before quantisation, ≥ 0 (the camera's gain and exposure time). []
  double exposure = 1.0;
  /// Worker threads over image rows, ≥ 0; 0 = std::thread::hardware_concurrency(). The result does not depend on it.
  int threads = 0;
};

/// Throws InvalidArgumentError naming the field ("options.…") for a value outside its range above.
void ValidateRenderOptions(const RenderOptions& options);

class Renderer {
 public:
  /// Validates the scene (ValidateRenderScene) and builds its acceleration structure (Embree BVH) once.
  explicit Renderer(RenderScene scene);
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// The scene, with the mesh poses set by SetMeshPose.
  [[nodiscard]] const RenderScene& Scene() const;

  /// Moves scene.meshes[index] to X_WM: an instance transform and a top-level rebuild, not a mesh rebuild. Throws
  /// InvalidArgumentError for an index out of range or a non-finite or non-rigid pose.
  void SetMeshPose(std::size_t index, const Eigen::Isometry3d& X_WM);

  /// One image of camera.sensor.width_px × height_px, 3 channels R, G, B, through the Tsai model. `rng` is needed
  /// (and used) only when options.pixel_noise_stddev > 0. Throws InvalidArgumentError for a bad camera
  /// (ValidateTsaiCamera, or a zero image size), a bad light, laser or options, or noise without an Rng.
  [[nodiscard]] Image Render(const TsaiCamera& camera, std::span<const PointLight> lights,
                             const LaserSheet* laser = nullptr, const RenderOptions& options = {},
                             Rng* rng = nullptr) const;

  /// The label (render_scene.hpp) of what the centre ray of each pixel hits, row-major, width × height — the same
  /// rays as Render's at one sample per pixel. Ground truth for tests and silhouettes for carving (§5.2.3).
  /// `threads` as RenderOptions::threads. Throws InvalidArgumentError for a bad camera.
  [[nodiscard]] std::vector<std::int32_t> Labels(const TsaiCamera& camera, int threads = 0) const;

  struct Hit {
    /// Distance along the ray's unit direction. [m]
    double distance_m = 0.0;
    /// The hit point, world frame. [m]
    Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
    /// Outward unit geometric normal of the surface hit, world frame (not turned towards the ray). []
    Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();
    /// What was hit (render_scene.hpp).
    std::int32_t label = kLabelNone;
    /// The triangle of the mesh hit, or −1 for anything else. []
    std::int32_t triangle = -1;
  };
  /// The first surface along the ray (double-precision hit point refined on the primitive), or nullopt. The
  /// direction need not be normalised. Throws InvalidArgumentError for a non-finite ray or a zero direction.
  [[nodiscard]] std::optional<Hit> CastRay(const Ray& ray) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace grasp
