#include "ParallelBondPhys.hpp"
#include <Python.h>
#include <mutex>
#ifdef YADE_OPENMP
#include <omp.h>
#endif

namespace yade {

YADE_PLUGIN((ParallelBondPhys));

namespace {
	// Last references to roles dropped inside a parallel loop, released at the next bond destroyed outside one. Never freed
	// themselves (no static destructor runs after Python's finalization).
	std::mutex& graveLock()
	{
		static auto* m = new std::mutex;
		return *m;
	}
	std::vector<shared_ptr<ParallelBondRole>>& grave()
	{
		static auto* g = new std::vector<shared_ptr<ParallelBondRole>>;
		return *g;
	}
}

// A role made in Python is held through boost.python's deleter, which needs the GIL. The InteractionLoop destroys bonds in
// its OpenMP threads, where the GIL cannot be taken (O.step holds it while it waits for them): there a last reference is kept
// for later; elsewhere the GIL is taken (PyGILState_Ensure works in the thread that holds it, and O.run's thread gets it).
ParallelBondPhys::~ParallelBondPhys()
{
	if (not role) return;
#ifdef YADE_OPENMP
	if (omp_in_parallel()) {
		const std::lock_guard<std::mutex> lock(graveLock());
		if (role.use_count() == 1) grave().push_back(std::move(role));
		else
			role.reset();
		return;
	}
#endif
	if (not Py_IsInitialized()) {
		new shared_ptr<ParallelBondRole>(std::move(role)); // too late to release it: keep it
		return;
	}
	const PyGILState_STATE state = PyGILState_Ensure();
	role.reset();
	{
		const std::lock_guard<std::mutex> lock(graveLock());
		grave().clear();
	}
	PyGILState_Release(state);
}

} // namespace yade
