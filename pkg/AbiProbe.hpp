// Copies core fields as C++ sees them, so tests can compare them with Python's view (catches a header/binary mismatch).
#pragma once

#include <core/GlobalEngine.hpp>

namespace yade {

class AbiProbe : public GlobalEngine {
public:
	void action() override;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(AbiProbe,GlobalEngine,
		"Reads core fields of the scene from C++ every step it runs (time step, iteration, one body's state, one interaction's geometry and physics) into its own attributes. "
		"A plugin built against headers that do not match the YADE binary reads them at wrong offsets; comparing them with what Python sees catches that.",
		((int,bodyId,0,,"Body whose state is read [-]."))
		((Vector2i,interactionIds,Vector2i(0,1),,"Particle ids of the interaction that is read [-]."))
		((Real,dt,0,Attr::readonly,"scene.dt as read from C++ [s]."))
		((long,iter,0,Attr::readonly,"scene.iter as read from C++ [-]."))
		((Real,time,0,Attr::readonly,"scene.time as read from C++ [s]."))
		((Vector3r,pos,Vector3r::Zero(),Attr::readonly,"Body position [m]."))
		((Vector3r,vel,Vector3r::Zero(),Attr::readonly,"Body velocity [m/s]."))
		((Real,mass,0,Attr::readonly,"Body mass [kg]."))
		((Real,radius,0,Attr::readonly,"Body radius, if a sphere [m]."))
		((Real,penetrationDepth,0,Attr::readonly,"ScGeom penetration depth of the interaction [m]."))
		((Vector3r,normal,Vector3r::Zero(),Attr::readonly,"ScGeom normal of the interaction [-]."))
		((Vector3r,contactPoint,Vector3r::Zero(),Attr::readonly,"ScGeom contact point of the interaction [m]."))
		((Real,kn,0,Attr::readonly,"NormShearPhys kn of the interaction [N/m]."))
		((Real,ks,0,Attr::readonly,"NormShearPhys ks of the interaction [N/m]."))
		((Vector3r,normalForce,Vector3r::Zero(),Attr::readonly,"NormShearPhys normal force of the interaction [N]."))
		((Vector3r,shearForce,Vector3r::Zero(),Attr::readonly,"NormShearPhys shear force of the interaction [N]."))
		((bool,found,false,Attr::readonly,"Whether the body and a real interaction with ScGeom and NormShearPhys were found."))
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(AbiProbe);

} // namespace yade
