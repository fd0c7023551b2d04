// Where the live view puts each fruit's label: next to its fruit, clear of the other labels
// (and, where it can be, of the other fruit), inside the view. Greedy, in the order given; each
// label takes the first free place of a few around its fruit, or the least crowded one.
#pragma once

#include <QRectF>
#include <QSizeF>

#include <vector>

namespace sorter::ui {

// `fruit`: each fruit's outline box, on screen; `sizes`: its label's size; `bounds`: the view.
std::vector<QRectF> placeLabels(const std::vector<QRectF>& fruit, const std::vector<QSizeF>& sizes,
                                const QRectF& bounds);

} // namespace sorter::ui
