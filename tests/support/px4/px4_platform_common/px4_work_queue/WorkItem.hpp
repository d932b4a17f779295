// STAND-IN, NOT PX4 CODE (see tests/support/px4/STANDIN.md).
#pragma once

namespace px4 {
struct wq_config_t {
	const char *name;
};
namespace wq_configurations {
static constexpr wq_config_t rate_ctrl{"wq:rate_ctrl"};
}

class WorkItem {
public:
	WorkItem(const char *name, const wq_config_t &config) { (void)name; (void)config; }
	virtual ~WorkItem() = default;
	// The work queue's call; the test driver stands in for the queue.
	void standin_run() { Run(); }
protected:
	virtual void Run() = 0;
};
} // namespace px4
