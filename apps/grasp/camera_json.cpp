#include "camera_json.hpp"

#include "cli_common.hpp"

namespace grasp::cli {

nlohmann::json CameraJson(const TsaiCamera& camera) {
  const SensorConstants& s = camera.sensor;
  return {{"sensor",
           {{"Ncx", s.ncx},
            {"Nfx", s.nfx},
            {"dx_m", s.dx_m},
            {"dy_m", s.dy_m},
            {"width_px", s.width_px},
            {"height_px", s.height_px}}},
          {"f_m", camera.f_m},
          {"kappa1_per_m2", camera.kappa1_per_m2},
          {"sx", camera.sx},
          {"Cx_px", camera.cx_px},
          {"Cy_px", camera.cy_px},
          {"R", ToJsonRowMajor(camera.R_CW)},
          {"T_m", ToJson(Eigen::Vector3d(camera.T_CW))},
          {"R_rpy_rad", ToJson(camera.RpyAngles())},
          {"X_WC", ToJson(camera.X_WC())}};
}

}  // namespace grasp::cli
