// Label placement: candidates below, above, right and left of the fruit, then further out; the
// cost of a place is its overlap with labels already placed (which must not be read through), then
// with other fruit (whose outlines should stay visible), then its distance from its own fruit.
#include "LabelLayout.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sorter::ui {
namespace {

double overlap(const QRectF& a, const QRectF& b) {
    const QRectF i = a.intersected(b);
    return i.isValid() ? i.width() * i.height() : 0.0;
}

// The rect moved by the least amount that puts it inside `bounds` (when it fits).
QRectF inside(QRectF r, const QRectF& bounds) {
    if (r.right() > bounds.right())
        r.moveRight(bounds.right());
    if (r.left() < bounds.left())
        r.moveLeft(bounds.left());
    if (r.bottom() > bounds.bottom())
        r.moveBottom(bounds.bottom());
    if (r.top() < bounds.top())
        r.moveTop(bounds.top());
    return r;
}

} // namespace

std::vector<QRectF> placeLabels(const std::vector<QRectF>& fruit, const std::vector<QSizeF>& sizes,
                                const QRectF& bounds) {
    std::vector<QRectF> placed;
    placed.reserve(fruit.size());
    constexpr double gap = 2;
    for (std::size_t i = 0; i < fruit.size() && i < sizes.size(); ++i) {
        const QRectF& f = fruit[i];
        const double w = sizes[i].width(), h = sizes[i].height();
        const QPointF c = f.center();
        std::vector<QRectF> candidates;
        for (int ring = 0; ring < 5; ++ring) { // next to the fruit, then a label's height out
            const double out = gap + ring * (h + gap);
            candidates.push_back({c.x() - w / 2, f.bottom() + out, w, h});            // below
            candidates.push_back({c.x() - w / 2, f.top() - out - h, w, h});           // above
            candidates.push_back({f.right() + out, c.y() - h / 2, w, h});             // right
            candidates.push_back({f.left() - out - w, c.y() - h / 2, w, h});          // left
            candidates.push_back({f.right() + out - w / 2, f.bottom() + out, w, h});  // below right
            candidates.push_back({f.left() - out - w / 2, f.bottom() + out, w, h});   // below left
            candidates.push_back({f.right() + out - w / 2, f.top() - out - h, w, h}); // above right
            candidates.push_back({f.left() - out - w / 2, f.top() - out - h, w, h});  // above left
        }
        QRectF best;
        double bestCost = std::numeric_limits<double>::infinity();
        for (int k = 0; k < int(candidates.size()); ++k) {
            const QRectF r = inside(candidates[std::size_t(k)], bounds);
            double labels = 0, others = 0;
            for (const QRectF& q : placed)
                labels += overlap(r, q);
            for (std::size_t j = 0; j < fruit.size(); ++j)
                if (j != i)
                    others += overlap(r, fruit[j]);
            const double cost = labels * 1000 + others * 10 + overlap(r, f) + k;
            if (cost < bestCost) {
                bestCost = cost;
                best = r;
            }
        }
        placed.push_back(best);
    }
    return placed;
}

} // namespace sorter::ui
