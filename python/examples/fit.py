import aniso

ggx = aniso.openpbr("ggx", roughness=0.3, anisotropy=0.6)  # OpenPBR's mapping: residual 0
takagi = aniso.fit(ggx.model, "takagi")                      # (a, b, 40) closest to that GGX
print(takagi)              # Fit(Takagi(a, b, 40.0), residual=..., converged=True, ...)
back = aniso.fit(takagi.model, "ggx", start=aniso.Ggx(0.05, 0.2))
print(back.model.parameters, aniso.fit_residual(ggx.model, back.model))
