import numpy as np
import aniso

gold = aniso.Fresnel.metal("gold")                    # measured eta + i k per RGB channel
iron = aniso.Fresnel.conductor(eta=(2.92, 2.95, 2.59), k=(3.10, 2.93, 2.77))  # any eta + i k
f82 = aniso.Fresnel.f82_tint(f0=(0.96, 0.79, 0.41), tint=(1.0, 0.95, 0.9))
cos = np.cos(np.radians([0, 45, 80, 89]))
print(gold.kind, gold.eval(cos))                      # float64, shape (4, 3)
bsdf = aniso.Bsdf.with_fresnel(aniso.Ggx(0.05, 0.3), f82)
f = bsdf.eval([0, 0, 1], [1, 0, 0], [0.3, 0, 1], [-0.3, 0, 1])   # RGB, shape (3,)
