// STAND-IN, NOT PX4 CODE (see tests/support/px4/STANDIN.md): a topic is its latest message
// and a generation count.
#pragma once
#include <stddef.h>
#include <string.h>

namespace uORB {
struct Topic {
	void *data;
	size_t size;
	unsigned generation;
};

class Subscription {
public:
	explicit Subscription(Topic *topic) : _topic(topic) {}
	bool updated() const { return _topic->generation != _last; }
	bool update(void *dst) { return updated() && copy(dst); }
	bool copy(void *dst) {
		memcpy(dst, _topic->data, _topic->size);
		_last = _topic->generation;
		return true;
	}
private:
	Topic *_topic;
	unsigned _last{0};
};
} // namespace uORB

#define ORB_ID(name) (&orb_standin_##name)
