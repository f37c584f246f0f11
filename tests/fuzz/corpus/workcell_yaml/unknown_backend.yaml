workcell: {arm: {backend: mujoco}, cameras: {eye: {backend: replay}}}
