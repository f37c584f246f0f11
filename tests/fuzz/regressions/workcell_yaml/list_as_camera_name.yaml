workcell: {cameras: {[eye]: {backend: replay}}}
