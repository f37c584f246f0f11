Ncx: 1
Nfx: 1
dx_m: 0
dy_m: 1e-5
Cx_px: 1
Cy_px: 1
sx: 1
