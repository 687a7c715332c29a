# A cup of water among a laptop and books: a filter for it, and a policy that aims the cup straight
# at the laptop in the simulated FR3. Run from the repository: PYTHONPATH=build/python python3 THIS
import numpy as np

import semsafe

context = semsafe.synthesize("cup of water", ["laptop", "books"])   # the offline reasoner
safety = semsafe.SafetyFilter("laptop_books", "cup of water", context=context)
ready = np.array([0, -np.pi / 4, 0, -3 * np.pi / 4, 0, np.pi / 2, np.pi / 4])   # rad
print("certify:", safety.certify(ready, np.full(7, 0.3)).status)

sim = semsafe.Sim("laptop_books", "cup of water", filter="semantic", context=context, steps=450)
obs, info = sim.reset(seed=1)
laptop = sim.objects["laptop"]["position"]
violations = 0
while not info["done"]:
    aim = np.clip(2.0 * (laptop - obs["tcp"]), -0.3, 0.3)   # m/s toward the laptop
    obs, info = sim.step(np.concatenate([aim, np.zeros(3)]))
    violations += len(info["violations"]) > 0
print(f"TCP to laptop at the end: {np.linalg.norm(laptop - obs['tcp']):.2f} m")
print("violations:", violations)
