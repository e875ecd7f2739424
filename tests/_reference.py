"""Independent numpy transcriptions of printed closed forms, used as test references.

Nothing here calls granvisc's kernels or generated code: these are the seed
paper's printed limits (52)-(59) (with chi restored in (55), see
derivations/NOTES.md) written out directly.
"""

import numpy as np


def cs_chi(phi):
    """Carnahan-Starling contact value, one species: (1 - phi/2)/(1 - phi)^3 (eq. (51) with s = 1)."""
    return (1 - phi / 2) / (1 - phi) ** 3


def chi_51(phi, x, d):
    """(51) for any number of species, transcribed from the paper (not granvisc.contact).

    chi_ij = 1/(1-phi) + (3/2) beta/(1-phi)^2 sigma_i sigma_j/sigma_ij
             + (1/2) beta^2/(1-phi)^3 (sigma_i sigma_j/sigma_ij)^2,  beta = (pi/6) sum_k n_k sigma_k^2,
    with n = phi / ((pi/6) sum_k x_k sigma_k^3) and sigma_ij the arithmetic mean (sigma_i + sigma_j)/2.
    """
    x = np.asarray(x, float)
    d = np.asarray(d, float)
    n = phi / (np.pi / 6 * np.sum(x * d**3))
    beta = np.pi / 6 * np.sum(n * x * d**2)
    s = len(d)
    chi = np.empty((s, s))
    for i in range(s):
        for j in range(s):
            q = d[i] * d[j] / ((d[i] + d[j]) / 2)
            chi[i, j] = 1 / (1 - phi) + 1.5 * beta / (1 - phi) ** 2 * q + 0.5 * beta**2 / (1 - phi) ** 3 * q**2
    return chi


def one_species(alpha, phi, thermostat="driven", cumulants=True):
    """(55)-(59) and (36) for one species in the reduced units (60)-(61) (v0 = sqrt(4T/m)).

    Units m = sigma = T = 1; n = 6 phi / pi.
    """
    n = 6 * phi / np.pi
    chi = cs_chi(phi)
    c = 32 * (1 - alpha) * (1 - 2 * alpha**2) / (81 - 17 * alpha + 30 * alpha**2 * (1 - alpha)) if cumulants else 0.0
    # per unit n: frequencies scale with n; write them per n so that phi = 0 works
    zeta = 4 / 3 * np.sqrt(np.pi) * chi * (1 - alpha**2) * (1 + 3 * c / 32)
    nu_eta = 16 / 5 * np.sqrt(np.pi) * chi * (1 - (1 - alpha) ** 2 / 4) * (1 - c / 64)
    xi = zeta if thermostat == "driven" else 0.0
    eta_k = 1.0 / (nu_eta - (xi + zeta) / 2) * (1 - 2 / 5 * (1 + alpha) * (1 - 3 * alpha) * phi * chi)  # x n/n
    eta = eta_k * (1 + 4 / 5 * phi * chi * (1 + alpha)) + 4 / 5 * np.sqrt(1 / np.pi) * phi * n * chi * (1 + alpha) * (1 - c / 32)
    nu = np.sqrt(np.pi) * 2.0  # nu / n with v0 = sqrt(4T/m) = 2
    return {
        "eta": nu * eta,
        "eta_kinetic": nu * eta_k,
        "eta_collisional": nu * (eta - eta_k),
        "zeta": zeta / nu,
        "c": c,
        "pressure": 1 + 2 * phi * chi * (1 + alpha),
    }


def elastic_binary(m, sigma, x, phi, chi):
    """(52)-(54) with (46) at zeta = xi = 0, T = 1, for a binary mixture; returns eta* (units (60)-(61)).

    ``chi`` is the 2x2 contact matrix.  The 2x2 system (46) is solved by hand.
    """
    m = np.asarray(m, float)
    sigma = np.asarray(sigma, float)
    x = np.asarray(x, float)
    n = phi / (np.pi / 6 * np.sum(x * sigma**3))
    ni = n * x
    sij = 0.5 * (sigma[:, None] + sigma[None, :])
    T = 1.0
    mu = m[:, None] / (m[:, None] + m[None, :])  # mu[i, j] = m_i/(m_i+m_j)
    tau = np.zeros((2, 2))
    for i in range(2):
        for j in range(2):
            for l in range(2):
                d_ij = 1.0 if i == j else 0.0
                d_jl = 1.0 if j == l else 0.0
                tau[i, j] += (  # per unit n (x_l instead of n_l), so that phi = 0 is allowed
                    16 / 15 * x[l] * sij[i, l] ** 2 * chi[i, l] / (m[i] + m[l]) ** 1.5
                    * np.sqrt(2 * np.pi * T * m[l] / m[i]) * (5 * m[i] * d_ij + 3 * m[l] * d_ij - 2 * m[i] * d_jl)
                )
    lam = -8 * np.pi / 15 * ni[None, :] * sij**3 / T * mu.T * chi  # Lambda_ij with mu_ji = mu.T[i, j]
    rhs = 1 / T - lam.sum(axis=1)
    X = np.linalg.solve(tau, rhs)  # = n eta_i / (n_i T_i^2)
    eta_k = x * T**2 * X
    eta = 0.0
    for i in range(2):
        eta += (1 + 8 * np.pi / 15 * sum(sij[i, j] ** 3 * chi[i, j] * ni[j] * mu[j, i] for j in range(2))) * eta_k[i]
        for j in range(2):
            eta += 4 / 15 * np.sqrt(2 * np.pi * m[i] * m[j] * T / (m[i] + m[j])) * ni[i] * ni[j] * sij[i, j] ** 4 * chi[i, j]
    nu_n = np.sqrt(np.pi) * sij[0, 1] ** 2 * np.sqrt(2 * T * (1 / m[0] + 1 / m[1]))  # nu / n, (61)
    return {"eta": nu_n * eta / T, "eta_kinetic": nu_n * eta_k.sum() / T}
