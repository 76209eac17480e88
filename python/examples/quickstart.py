import numpy as np
import aniso

takagi = aniso.Microfacet(1, 4, 40)                   # a, b, c of eq. 6
ohira = aniso.Ohira.matched_to(takagi)                # eq. 5 with (p, q, r) = (a, b, c/2)
normal, light, eye = [0, 1, 0], [1, 1.2, 0.4], [0.2, 0.9, 1]   # need not be unit
theta = np.radians(np.arange(0, 360, 0.5))            # round the top of the brushed cylinder
top = np.stack([0.5 * np.cos(theta), 0 * theta, 0.5 * np.sin(theta)], -1)
tangent = aniso.Spun([0, 0, 0], [0, 1, 0]).tangents(top, normal)   # circles about y
phi = takagi.eval(normal, tangent, light, eye)        # eq. 9, shape (720,)
chord = ohira.eval(normal, tangent, light, eye)
print("highlight centres:", np.degrees(theta[np.argmax(phi)]), np.degrees(theta[np.argmax(chord)]))
rgb = aniso.Material.metal([0.91, 0.92, 0.92], takagi).shade(normal, tangent, light, eye)  # eq. 7
steel = aniso.Bsdf.conductor(takagi, "steel")         # or an RGB F0
L, pdf, weight = steel.sample(normal, tangent, eye, np.random.rand(720, 2))
