// Parameters shared by every parallel bond of one role (fibre, matrix, interface primary, interface softening, ...).
#pragma once

#include <lib/high-precision/Constants.hpp>
#include <lib/serialization/Serializable.hpp>

namespace yade {

class ParallelBondRole : public Serializable {
	// Last validated input, so that a rejected assignment can be undone and the changed attribute identified.
	struct Inputs {
		Real        kn, ks, GIc, GIIc, sigmaC, tauC, radiusMultiplier, momentFactor, alpha, eta;
		std::string criterion;
	};
	enum class Criterion { linear, power, BK };
	Criterion kind = Criterion::linear; // criterion, parsed by postLoad
	Real      cI = 0, cII = 0;          // 1/(2 k_n G_Ic), 1/(2 k_s G_IIc) [1/Pa²], set by postLoad
	Inputs    accepted {};              // kn == 0 until the first validation
	void      restore();
	void      check(const char* attr, Real value, bool allowZero) const;
	Real      deriveEnergy(const char* energyName, Real& energy, const char* strengthName, Real& strength, Real k, Real oldEnergy, Real oldStrength) const;

public:
	// Cross-section of a bond between spheres of radii r1, r2: radius, area, second moment I and polar moment J = 2I, with the
	// constants of this role's equations for it (parameters once per bond type: a lattice has a few types, and the bond loop
	// reads them instead of recomputing a section and three divisions per bond).
	struct Section {
		Real radius, area, inertia, polar;
		Real knA, ksA, knI, ksJ; // stiffnesses: k_n A, k_s A [N/m], k_n I, k_s J [N·m/rad]
		Real invArea;            // 1/A [1/m²]
		Real bendFactor;         // beta R_b / I [1/m³]: the bending moment's share of sigma (Eq. 8)
		Real twistFactor;        // beta R_b / J [1/m³]: the twisting moment's share of tau (Eq. 9)
	};
	Section section(Real r1, Real r2) const
	{
		const Real r = radiusMultiplier * math::min(r1, r2);
		const Real a = Mathr::PI * r * r;
		const Real i = 0.25 * a * r * r, j = 0.5 * a * r * r;
		return Section { r, a, i, j, kn * a, ks * a, kn * i, ks * j, 1 / a, momentFactor * r / i, momentFactor * r / j };
	}
	// Normal force of an opening u_n since bonding [N], tension positive: F_n = k_n A u_n (Eq. 4).
	Real normalForce(Real opening, const Section& s) const { return s.knA * opening; }
	// Shear stiffness of the bond, k_s A [N/m]: the shear force grows by -k_s A times the shear increment (Eq. 5).
	Real shearStiffness(const Section& s) const { return s.ksA; }
	// Bending moment k_n I theta_b [N·m] of a relative bending rotation theta_b, twisting moment k_s J theta_t n (Eqs. 6-7).
	Vector3r bendingMoment(const Vector3r& bending, const Section& s) const { return s.knI * bending; }
	Vector3r twistingMoment(Real twist, const Vector3r& normal, const Section& s) const { return (s.ksJ * twist) * normal; }
	// Tractions of a bond (Eqs. 8-9): sigma = F_n/A + beta |M_b| R_b/I [Pa] (tension positive) and the square of
	// tau = |F_s|/A + beta |M_t| R_b/J [Pa²]. fn: normal force, tension positive [N]; fs2: squared shear force [N²]; mb, mt:
	// magnitudes of the bending and twisting moments [N·m]. The square root of fs2 is taken only where moments add to tau.
	struct Tractions {
		Real sigma, tau2;
	};
	Tractions tractions(Real fn, Real fs2, Real mb, Real mt, const Section& s) const
	{
		if (not moments) return Tractions { fn * s.invArea, fs2 * s.invArea * s.invArea };
		const Real tau = math::sqrt(fs2) * s.invArea + mt * s.twistFactor;
		return Tractions { fn * s.invArea + mb * s.bendFactor, tau * tau };
	}
	// Energy release rates [J/m²] of a bond's tractions, G_I = <sigma>^2/(2 k_n) and G_II = tau^2/(2 k_s) (Eqs. 4-9).
	struct Release {
		Real GI, GII;
	};
	Release release(const Tractions& t) const
	{
		const Real tension = math::max(t.sigma, Real(0));
		return Release { tension * tension / (2 * kn), (ks > 0) ? t.tau2 / (2 * ks) : Real(0) };
	}
	// Failure index of the mixed-mode criterion, homogeneous of degree 1 in (G_I, G_II), the bond failing when it reaches 1:
	// linear, the left side of Eq. 10, G_I/G_Ic + G_II/G_IIc; power law, ((G_I/G_Ic)^alpha + (G_II/G_IIc)^alpha)^(1/alpha);
	// Benzeggagh-Kenane, G / (G_Ic + (G_IIc - G_Ic) (G_II/G)^eta) with G = G_I + G_II.
	Real failureIndex(const Release& g) const
	{
		switch (kind) {
			case Criterion::linear: return g.GI / GIc + g.GII / GIIc;
			case Criterion::power: return math::pow(math::pow(g.GI / GIc, alpha) + math::pow(g.GII / GIIc, alpha), 1 / alpha);
			case Criterion::BK: {
				const Real total = g.GI + g.GII;
				if (total <= 0) return 0;
				return total / (GIc + (GIIc - GIc) * math::pow(g.GII / total, eta));
			}
		}
		return 0;
	}
	// The same from the tractions; Eq. 10 as <sigma>^2 c_I + tau^2 c_II, c_I = 1/(2 k_n G_Ic), c_II = 1/(2 k_s G_IIc), with no
	// division per bond (the bond loop's case).
	Real failureIndex(const Tractions& t) const
	{
		if (kind != Criterion::linear) return failureIndex(release(t));
		const Real tension = math::max(t.sigma, Real(0));
		return tension * tension * cI + t.tau2 * cII;
	}
	bool fails(const Tractions& t) const { return failureIndex(t) >= 1; } // Eq. 10 or the chosen criterion (failure at index 1)
	// Elastic energy held by a bond [J], from the squared force and moment magnitudes.
	Real storedEnergy(Real fn2, Real fs2, Real mb2, Real mt2, const Section& s) const
	{
		Real energy = 0.5 * fn2 / s.knA;
		if (ks > 0) energy += 0.5 * fs2 / s.ksA;
		if (moments) {
			energy += 0.5 * mb2 / s.knI;
			if (ks > 0) energy += 0.5 * mt2 / s.ksJ;
		}
		return energy;
	}
	// The same functions over arrays, for Python (statics, quasi-static growth, energy split, tests): one source.
	boost::python::dict pySection(const std::vector<Real>& r1, const std::vector<Real>& r2) const;
	boost::python::list pyNormalForce(const std::vector<Real>& opening, const std::vector<Real>& r1, const std::vector<Real>& r2) const;
	boost::python::dict pyResponse(
	        const std::vector<Real>& fn,
	        const std::vector<Real>& fs,
	        const std::vector<Real>& mb,
	        const std::vector<Real>& mt,
	        const std::vector<Real>& r1,
	        const std::vector<Real>& r2) const;
	boost::python::list pyFailureIndex(const std::vector<Real>& GI, const std::vector<Real>& GII) const;
	void                postLoad(ParallelBondRole&);

	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(ParallelBondRole,Serializable,
		"Parameters of one role of parallel bonds (the fibre bond, matrix bond, interface primary bond and interface softening bond of Wan, Sheng, McCarthy, Yang, *A novel approach for 3D discrete element modelling the progressive delamination in unidirectional CFRP composites*, Engineering Fracture Mechanics 277 (2023) 108982: 'the paper' below), held once and shared by all :yref:`ParallelBondPhys` of that role.\n\n"
		"The bond is linear elastic and brittle (paper Eqs. 4-10): normal and shear stiffnesses per unit area $k_n$, $k_s$, strengths $\\sigma_c=\\sqrt{2k_nG_{Ic}}$, $\\tau_c=\\sqrt{2k_sG_{IIc}}$ (Eqs. 8-9), failure when $G_I/G_{Ic}+G_{II}/G_{IIc}\\ge1$ (Eq. 10) with $G_I=\\langle\\sigma\\rangle^2/(2k_n)$, $G_{II}=\\tau^2/(2k_s)$.\n\n"
		"Give either the fracture energies or the strengths: assigning :yref:`GIc<ParallelBondRole.GIc>` updates :yref:`sigmaC<ParallelBondRole.sigmaC>` and the other way round; changing :yref:`kn<ParallelBondRole.kn>` keeps the energy and updates the strength. "
		"Invalid values (non-positive stiffness or energy, NaN) raise ValueError naming the attribute and leave the role unchanged.",
		((std::string,name,"bond",,"Name of the role, e.g. ``fibre``, ``matrix``, ``primary``, ``softening``."))
		((int,id,0,,"Integer tag of the role, written into the break record (:yref:`ParallelBondBreakRecord.role`) [-]."))
		((Real,kn,1.2e12,Attr::triggerPostLoad,"Normal stiffness per unit area $k_n$ [Pa/m]; > 0."))
		((Real,ks,1.2e12,Attr::triggerPostLoad,"Shear stiffness per unit area $k_s$ [Pa/m]; >= 0."))
		((Real,GIc,643.,Attr::triggerPostLoad,"Mode I critical energy release rate $G_{Ic}$ [J/m²]; > 0 (``inf`` for a bond that cannot fail in tension)."))
		((Real,GIIc,643.,Attr::triggerPostLoad,"Mode II critical energy release rate $G_{IIc}$ [J/m²]; > 0 (``inf`` for a bond that cannot fail in shear)."))
		((Real,sigmaC,0.,Attr::triggerPostLoad,"Tensile strength $\\sigma_c=\\sqrt{2k_nG_{Ic}}$ [Pa] (Eq. 8); derived from :yref:`GIc<ParallelBondRole.GIc>` unless assigned."))
		((Real,tauC,0.,Attr::triggerPostLoad,"Shear strength $\\tau_c=\\sqrt{2k_sG_{IIc}}$ [Pa] (Eq. 9); derived from :yref:`GIIc<ParallelBondRole.GIIc>` unless assigned."))
		((bool,breakable,true,,"Whether bonds of this role can fail at all; unbreakable roles skip the failure check [-]."))
		((Real,radiusMultiplier,1.,Attr::triggerPostLoad,"Bond radius multiplier $\\lambda$, bond radius $R_b=\\lambda\\min(R_1,R_2)$ [-]; > 0."))
		((bool,moments,false,,"Whether bonds of this role carry bending and twisting moments ($k_nI$ and $k_sJ$ per unit relative rotation, $I=\\pi R_b^4/4$, $J=2I$); needs :yref:`Ig2_Sphere_Sphere_ScGeom6D`. Roles without moments do not compute them."))
		((Real,momentFactor,1.,Attr::triggerPostLoad,"Moment-contribution factor $\\beta$ of the failure tractions, $\\sigma=F_n/A+\\beta|M_b|R_b/I$, $\\tau=|F_s|/A+\\beta|M_t|R_b/J$ [-]; >= 0."))
		((std::string,criterion,"linear",Attr::triggerPostLoad,"Mixed-mode failure criterion: ``linear`` (Eq. 10, $G_I/G_{Ic}+G_{II}/G_{IIc}=1$), ``power`` ($(G_I/G_{Ic})^\\alpha+(G_{II}/G_{IIc})^\\alpha=1$, exponent :yref:`alpha<ParallelBondRole.alpha>`) or ``BK`` (Benzeggagh-Kenane, $G_I+G_{II}=G_{Ic}+(G_{IIc}-G_{Ic})(G_{II}/(G_I+G_{II}))^\\eta$, exponent :yref:`eta<ParallelBondRole.eta>`; needs finite $G_{Ic}$, $G_{IIc}$). The strengths stay $\\sigma_c=\\sqrt{2k_nG_{Ic}}$, $\\tau_c=\\sqrt{2k_sG_{IIc}}$."))
		((Real,alpha,1.,Attr::triggerPostLoad,"Exponent $\\alpha$ of the ``power`` criterion [-]; finite, > 0 (1 is Eq. 10)."))
		((Real,eta,1.,Attr::triggerPostLoad,"Exponent $\\eta$ of the ``BK`` criterion [-]; finite, > 0."))
		,
		/* ctor */ postLoad(*this);,
		/* py */
		.def("section",&ParallelBondRole::pySection,(boost::python::arg("r1"),boost::python::arg("r2")),
			"Cross-sections of bonds of this role between particles of radii *r1*, *r2* (sequences or numpy arrays, [m]): dict of lists ``radius`` $R_b$ [m], ``area`` $A$ [m²], ``inertia`` $I$ and ``polar`` $J=2I$ [m⁴], as the law and the engine use them.")
		.def("normalForce",&ParallelBondRole::pyNormalForce,(boost::python::arg("opening"),boost::python::arg("r1"),boost::python::arg("r2")),
			"Normal force $F_n=k_nAu_n$ (Eq. 4, tension positive) [N] of bonds of this role opened by *opening* $u_n$ [m] since bonding, between particles of radii *r1*, *r2* [m] (sequences or numpy arrays, or length 1 to repeat): a list.")
		.def("response",&ParallelBondRole::pyResponse,(boost::python::arg("fn"),boost::python::arg("fs"),boost::python::arg("mb"),boost::python::arg("mt"),boost::python::arg("r1"),boost::python::arg("r2")),
			"What the law and the engine compute from a bond's normal force *fn* (tension positive) [N], shear-force, bending- and twisting-moment magnitudes *fs* [N], *mb*, *mt* [N·m] between particles of radii *r1*, *r2* [m] (equal-length sequences or numpy arrays, or length 1 to repeat): dict of lists ``sigma``, ``tau`` (tractions, Eqs. 8-9) [Pa], ``GI``, ``GII`` (release rates) [J/m²], ``failureIndex`` (left side of Eq. 10: the bond fails at 1) [-] and ``storedEnergy`` [J].")
		.def("failureIndex",&ParallelBondRole::pyFailureIndex,(boost::python::arg("GI"),boost::python::arg("GII")),
			"Failure index of the role's :yref:`criterion<ParallelBondRole.criterion>` (left side of Eq. 10 for ``linear``; 1 on the envelope, homogeneous of degree 1) at release rates *GI*, *GII* [J/m²] (equal-length sequences or numpy arrays, or length 1 to repeat): a list [-]. The same function the bonds fail by; for a crack at mode ratio $\\psi=G_{II}/G$ the critical energy is $G_c=1/$``failureIndex``$(1-\\psi,\\psi)$ (``delam.lefm.critical_energy``).")
	);
	// clang-format on
	DECLARE_LOGGER;
};
REGISTER_SERIALIZABLE(ParallelBondRole);

} // namespace yade
