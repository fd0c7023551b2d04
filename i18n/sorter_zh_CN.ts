<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="zh_CN">
<context>
    <name>ArmCalibration</name>
    <message>
        <source>the base&apos;s x</source>
        <translation>底座 x</translation>
    </message>
    <message>
        <source>the base&apos;s y</source>
        <translation>底座 y</translation>
    </message>
    <message>
        <source>the base&apos;s height</source>
        <translation>底座高度</translation>
    </message>
    <message>
        <source>the base&apos;s yaw</source>
        <translation>底座偏航</translation>
    </message>
    <message>
        <source>the base&apos;s tilt about x</source>
        <translation>底座绕 x 轴的倾斜</translation>
    </message>
    <message>
        <source>the base&apos;s tilt about y</source>
        <translation>底座绕 y 轴的倾斜</translation>
    </message>
    <message>
        <source>joint 2&apos;s zero</source>
        <translation>关节 2 的零点</translation>
    </message>
    <message>
        <source>joint 3&apos;s zero</source>
        <translation>关节 3 的零点</translation>
    </message>
    <message>
        <source>joint 4&apos;s zero</source>
        <translation>关节 4 的零点</translation>
    </message>
    <message>
        <source>the upper arm&apos;s length</source>
        <translation>大臂长度</translation>
    </message>
    <message>
        <source>the forearm&apos;s length</source>
        <translation>小臂长度</translation>
    </message>
    <message>
        <source>sighting %1 puts the marker behind the camera: check the camera&apos;s table pose</source>
        <translation>观测 %1 使标记球位于相机后方：请检查相机的台面位姿</translation>
    </message>
    <message>
        <source>the fit did not settle in %1 iterations: check that the poses and the cell file belong together</source>
        <translation>拟合在 %1 次迭代内未稳定：请检查这些位姿与单元文件是否匹配</translation>
    </message>
    <message>
        <source> and </source>
        <translation>和</translation>
    </message>
    <message>
        <source>, </source>
        <translation>、</translation>
    </message>
    <message>
        <source>%1 (+-%2 mm at the claw)</source>
        <translation>%1（夹爪处 +-%2 mm）</translation>
    </message>
    <message>
        <source>%1 (not seen at all)</source>
        <translation>%1（完全无法观测）</translation>
    </message>
    <message>
        <source>%1; condition number %2</source>
        <translation>%1；条件数 %2</translation>
    </message>
    <message>
        <source>infinite</source>
        <translation>无穷大</translation>
    </message>
    <message>
        <source>%1 sightings cannot determine %2 parameters: take more poses</source>
        <translation>%1 次观测无法确定 %2 个参数：请采集更多位姿</translation>
    </message>
    <message>
        <source>%1 points cannot determine %2 parameters: take more points</source>
        <translation>%1 个点无法确定 %2 个参数：请增加点</translation>
    </message>
    <message>
        <source>these poses do not determine %1: spread the poses over the working area, at several heights and pitches</source>
        <translation>这些位姿无法确定%1：请将位姿分布在整个工作区内，并采用多种高度和俯仰角</translation>
    </message>
    <message>
        <source>these points do not determine %1: spread the points over the table, near and far from the base and to both sides</source>
        <translation>这些点无法确定%1：请将点分布在台面各处，离底座有近有远，并分布在两侧</translation>
    </message>
    <message>
        <source>the joints&apos; zeros held at the cell file&apos;s: %1 points give the base&apos;s pose; %2 or more also give the zeros</source>
        <translation>关节零点保持为单元文件中的值：%1 个点可求出底座位姿；%2 个或更多点还可求出零点</translation>
    </message>
    <message>
        <source>%1 held at the cell file&apos;s value: these poses do not determine it</source>
        <translation>%1保持为单元文件中的值：这些位姿无法确定它</translation>
    </message>
    <message>
        <source>%1 held at the cell file&apos;s value: these points do not determine it</source>
        <translation>%1保持为单元文件中的值：这些点无法确定它</translation>
    </message>
    <message>
        <source>the fit did not converge: check that the poses and the cell file belong together</source>
        <translation>拟合未收敛：请检查这些位姿与单元文件是否匹配</translation>
    </message>
    <message>
        <source>not checked: no pose could be predicted from the others; take more and calibrate again</source>
        <translation>未检验：没有任何位姿能由其余位姿预测；请采集更多位姿后重新标定</translation>
    </message>
    <message>
        <source>not checked: no point could be predicted from the others; take more and calibrate again</source>
        <translation>未检验：没有任何点能由其余点预测；请增加点后重新标定</translation>
    </message>
    <message>
        <source>held-out error %1 mm RMS, %2 mm at worst over %3 poses</source>
        <translation>留出误差 RMS %1 mm，最差 %2 mm（共 %3 个位姿）</translation>
    </message>
    <message>
        <source>held-out error %1 mm RMS, %2 mm at worst over %3 points</source>
        <translation>留出误差 RMS %1 mm，最差 %2 mm（共 %3 个点）</translation>
    </message>
    <message>
        <source>good: %1; the claw should land within about %2 mm</source>
        <translation>良好：%1；夹爪落点误差应在约 %2 mm 以内</translation>
    </message>
    <message>
        <source>usable: %1; grasps may still need the height search</source>
        <translation>可用：%1；抓取可能仍需高度搜索</translation>
    </message>
    <message>
        <source>poor: %1; do not apply it</source>
        <translation>较差：%1；请勿应用</translation>
    </message>
    <message>
        <source>%1; pose %2 disagrees with the others (%3 mm): was the marker seen clearly there?</source>
        <translation>%1；位姿 %2 与其余位姿不一致（%3 mm）：该处是否清楚地看到了标记球？</translation>
    </message>
    <message>
        <source>%1; point %2 disagrees with the others (%3 mm): was the tip on the mark there?</source>
        <translation>%1；点 %2 与其余点不一致（%3 mm）：该处夹爪尖端是否在标记点上？</translation>
    </message>
</context>
<context>
    <name>ArmCalibrationCell</name>
    <message>
        <source>the base would be placed beyond what a cell file holds (height within 500 mm, tilt within 20 deg): check the camera&apos;s table pose and the marker&apos;s place, then calibrate again</source>
        <translation>底座位置将超出单元文件所能容纳的范围（高度在 500 mm 以内，倾斜在 20 deg 以内）：请检查相机的台面位姿和标记球的位置，然后重新标定</translation>
    </message>
    <message>
        <source>servo %1: its zero would move to %2 us, outside its pulse limits: check the servo&apos;s horn (it may be a tooth off)</source>
        <translation>舵机 %1：其零点将移到 %2 us，超出其脉冲限位：请检查舵机的舵盘（可能错装了一个齿）</translation>
    </message>
    <message>
        <source>the waiting pose after calibration: %1</source>
        <translation>标定后的等待位姿：%1</translation>
    </message>
    <message>
        <source>%1: &apos;points&apos; must list the table points, each {table_mm: [x, y, z]} with pulses_us or joints_deg</source>
        <translation>%1：&apos;points&apos; 必须列出台面上的点，每个为 {table_mm: [x, y, z]}，并带有 pulses_us 或 joints_deg</translation>
    </message>
    <message>
        <source>%1: point %2</source>
        <translation>%1：点 %2</translation>
    </message>
    <message>
        <source>%1: must be a mapping</source>
        <translation>%1：必须是映射</translation>
    </message>
    <message>
        <source>%1: malformed file: %2</source>
        <translation>%1：文件格式错误：%2</translation>
    </message>
</context>
<context>
    <name>ArmCalibrationRun</name>
    <message>
        <source>cancelled: nothing was changed</source>
        <translation>已取消：未做任何更改</translation>
    </message>
    <message>
        <source>the arm did not reach pose %1: %2</source>
        <translation>机械臂未到达位姿 %1：%2</translation>
    </message>
    <message>
        <source>no frame at pose %1: %2</source>
        <translation>位姿 %1 处没有帧：%2</translation>
    </message>
    <message>
        <source>marker at (%1, %2) px, %3 px from where the cell file puts it</source>
        <translation>标记球位于 (%1, %2) px，距单元文件给出的位置 %3 px</translation>
    </message>
    <message>
        <source>pose left out: %1</source>
        <translation>已略去此位姿：%1</translation>
    </message>
</context>
<context>
    <name>ArmModel</name>
    <message>
        <source>D-H row %1 has a value that is not a number</source>
        <translation>D-H 第 %1 行有一个值不是数字</translation>
    </message>
    <message>
        <source>joint %1 limits are not an interval (min must be &lt;= max)</source>
        <translation>关节 %1 的限位不是区间（min 必须 &lt;= max）</translation>
    </message>
    <message>
        <source>joint %1 limits must lie within [-360, 360] deg and span at most 360 deg</source>
        <translation>关节 %1 的限位必须在 [-360, 360] deg 内，且跨度不超过 360 deg</translation>
    </message>
    <message>
        <source>servo count must be between 4 and 32</source>
        <translation>舵机数量必须在 4 到 32 之间</translation>
    </message>
    <message>
        <source>pitch search range is not an interval (min must be &lt;= max)</source>
        <translation>俯仰角搜索范围不是区间（min 必须 &lt;= max）</translation>
    </message>
    <message>
        <source>pitch search range must lie within [-180, 180] deg</source>
        <translation>俯仰角搜索范围必须在 [-180, 180] deg 内</translation>
    </message>
    <message>
        <source>pitch search step must be between 0.01 and 90 deg</source>
        <translation>俯仰角搜索步长必须在 0.01 到 90 deg 之间</translation>
    </message>
    <message>
        <source>arm is not of the supported class: joint 1 must yaw the arm (alpha1 = +90 deg), joints 2-4 must form a planar chain (alpha2 = alpha3 = 0, d2 = d3 = d4 = 0, a2, a3 &gt; 0)</source>
        <translation>机械臂不属于支持的类别：关节 1 必须使机械臂偏航（alpha1 = +90 deg），关节 2-4 必须构成平面链（alpha2 = alpha3 = 0，d2 = d3 = d4 = 0，a2, a3 &gt; 0）</translation>
    </message>
</context>
<context>
    <name>ArmPoses</name>
    <message>
        <source>at least 8 poses are needed to calibrate the arm with the camera</source>
        <translation>用相机标定机械臂至少需要 8 个位姿</translation>
    </message>
    <message>
        <source>the camera model is not usable: %1</source>
        <translation>相机模型不可用：%1</translation>
    </message>
    <message>
        <source>only %1 poses put the marker in the camera&apos;s view within the servos&apos; limits and clear of the bins: check the camera&apos;s table pose and the cell file</source>
        <translation>在舵机限位内且避开料箱的位姿中，只有 %1 个能让标记球进入相机视野：请检查相机的台面位姿和单元文件</translation>
    </message>
</context>
<context>
    <name>BoardDetector</name>
    <message>
        <source>the corners found do not form a chessboard&apos;s grid (%1 of %2 are not corners of its squares)</source>
        <translation>找到的角点不构成棋盘格网格（%2 个中有 %1 个不是其方格的角点）</translation>
    </message>
    <message>
        <source>the corners found step over every second square</source>
        <translation>找到的角点每隔一个方格跳过一个</translation>
    </message>
    <message>
        <source>first row</source>
        <translation>第一行</translation>
    </message>
    <message>
        <source>last row</source>
        <translation>最后一行</translation>
    </message>
    <message>
        <source>first column</source>
        <translation>第一列</translation>
    </message>
    <message>
        <source>last column</source>
        <translation>最后一列</translation>
    </message>
    <message>
        <source>the board has more inner corners than asked for (its squares go on past the %1)</source>
        <translation>标定板的内角点多于所要求的数目（其方格延伸到%1之外）</translation>
    </message>
    <message>
        <source>the corners found do not lie on a regular grid</source>
        <translation>找到的角点不在规则网格上</translation>
    </message>
    <message>
        <source> within the budget of %1 ms</source>
        <translation>（在 %1 ms 的时限内）</translation>
    </message>
    <message>
        <source> (the classic search was skipped: earlier ones are still running)</source>
        <translation>（已跳过经典搜索：之前的搜索仍在运行）</translation>
    </message>
    <message>
        <source>the image is empty</source>
        <translation>图像为空</translation>
    </message>
    <message>
        <source>the image must be an 8-bit grey or colour image</source>
        <translation>图像必须是 8 位灰度或彩色图像</translation>
    </message>
    <message>
        <source>no %1 board found%2: is the whole board in view, sharp, and of this size (inner corners)?</source>
        <translation>未找到 %1 标定板%2：整个标定板是否都在视野内、清晰，且为此尺寸（内角点）？</translation>
    </message>
    <message>
        <source>the board is blurred (its edges spread over %1 px): hold it still, focus, or add light</source>
        <translation>标定板模糊（其边缘扩散到 %1 px）：请保持静止、对焦或增加照明</translation>
    </message>
    <message>
        <source>not a %1 board: %2; give the board&apos;s real size, counting inner corners</source>
        <translation>不是 %1 标定板：%2；请按内角点数给出标定板的实际尺寸</translation>
    </message>
</context>
<context>
    <name>BoardSpec</name>
    <message>
        <source>the board needs at least 3 x 3 inner corners</source>
        <translation>标定板至少需要 3 x 3 个内角点</translation>
    </message>
    <message>
        <source>a square board (%1 x %2) is ambiguous under rotation: use one with different column and row counts</source>
        <translation>行列数相同的标定板（%1 x %2）在旋转时方向有歧义：请使用行数与列数不同的标定板</translation>
    </message>
    <message>
        <source>the square size must be a positive length in mm</source>
        <translation>方格尺寸必须是以 mm 为单位的正长度</translation>
    </message>
</context>
<context>
    <name>Calibrator</name>
    <message>
        <source>calibration failed: %1</source>
        <translation>标定失败：%1</translation>
    </message>
    <message>
        <source>outlier: reprojection RMS %1 px is %2 times the median %3 px (corners misplaced, a second board, or the board moved)</source>
        <translation>离群值：重投影 RMS %1 px 是中位数 %3 px 的 %2 倍（角点错位、出现第二块标定板，或标定板移动了）</translation>
    </message>
    <message>
        <source>has %1 corners, the board %2</source>
        <translation>有 %1 个角点，而标定板有 %2 个</translation>
    </message>
    <message>
        <source>cancelled</source>
        <translation>已取消</translation>
    </message>
    <message>
        <source>only %1 usable view (at least %2 needed): capture more views of the whole board</source>
        <translation>仅有 %1 个可用视图（至少需要 %2 个）：请采集更多包含整个标定板的视图</translation>
    </message>
    <message>
        <source>only %1 usable views (at least %2 needed): capture more views of the whole board</source>
        <translation>仅有 %1 个可用视图（至少需要 %2 个）：请采集更多包含整个标定板的视图</translation>
    </message>
    <message>
        <source>calibration did not converge to a usable camera: capture views that tilt the board and cover the image</source>
        <translation>标定未收敛到可用的相机模型：请采集标定板有倾斜且覆盖整幅图像的视图</translation>
    </message>
</context>
<context>
    <name>CameraModel</name>
    <message>
        <source>a camera parameter is not a number</source>
        <translation>有相机参数不是数字</translation>
    </message>
    <message>
        <source>a distortion coefficient is not a number</source>
        <translation>有畸变系数不是数字</translation>
    </message>
    <message>
        <source>focal lengths fx and fy must be positive</source>
        <translation>焦距 fx 和 fy 必须为正</translation>
    </message>
    <message>
        <source>image size must be positive</source>
        <translation>图像尺寸必须为正</translation>
    </message>
    <message>
        <source>pixel pitch dx and dy must be positive</source>
        <translation>像元间距 dx 和 dy 必须为正</translation>
    </message>
    <message>
        <source>the table pose&apos;s rotation is not a rotation matrix</source>
        <translation>台面位姿的旋转不是旋转矩阵</translation>
    </message>
    <message>
        <source>the camera must be above the table (positive height)</source>
        <translation>相机必须位于台面上方（高度为正）</translation>
    </message>
</context>
<context>
    <name>CameraService</name>
    <message>
        <source>the camera is closed</source>
        <translation>相机已关闭</translation>
    </message>
    <message>
        <source>the cell&apos;s camera was changed; close the wizard and open it again</source>
        <translation>单元的相机已更换；请关闭向导后重新打开</translation>
    </message>
    <message>
        <source>the camera stays with the loop while it sorts: stop it to calibrate</source>
        <translation>分拣期间相机由循环使用：请先停止分拣再标定</translation>
    </message>
    <message>
        <source>the calibration wizard has the camera; finish or close it first</source>
        <translation>标定向导正在使用相机；请先完成或关闭向导</translation>
    </message>
</context>
<context>
    <name>CaptureGuide</name>
    <message>
        <source>no image size: capture a view first</source>
        <translation>没有图像尺寸：请先采集一个视图</translation>
    </message>
    <message>
        <source>capture more views: %1 of at least %2</source>
        <translation>请采集更多视图：已有 %1 个，至少需要 %2 个</translation>
    </message>
    <message>
        <source>top left</source>
        <translation>左上</translation>
    </message>
    <message>
        <source>top right</source>
        <translation>右上</translation>
    </message>
    <message>
        <source>bottom left</source>
        <translation>左下</translation>
    </message>
    <message>
        <source>bottom right</source>
        <translation>右下</translation>
    </message>
    <message>
        <source>, </source>
        <translation>、</translation>
    </message>
    <message>
        <source>cover the corners of the image with the board: %1</source>
        <translation>请用标定板覆盖图像的角落：%1</translation>
    </message>
    <message>
        <source>move the board over the parts of the image it has not covered yet</source>
        <translation>请将标定板移到图像中尚未覆盖的部分</translation>
    </message>
    <message>
        <source>turn the board so that its right edge comes nearer to the camera</source>
        <translation>请转动标定板，使其右边缘更靠近相机</translation>
    </message>
    <message>
        <source>turn the board so that its left edge comes nearer to the camera</source>
        <translation>请转动标定板，使其左边缘更靠近相机</translation>
    </message>
    <message>
        <source>tip the board so that its bottom edge comes nearer to the camera</source>
        <translation>请倾斜标定板，使其下边缘更靠近相机</translation>
    </message>
    <message>
        <source>tip the board so that its top edge comes nearer to the camera</source>
        <translation>请倾斜标定板，使其上边缘更靠近相机</translation>
    </message>
    <message>
        <source>show the board nearer to and farther from the camera</source>
        <translation>请在离相机更近和更远处展示标定板</translation>
    </message>
</context>
<context>
    <name>CellSimulation</name>
    <message>
        <source>the simulated table does not follow a real arm: it knows only the pulses the external board reports, not where its servos really are, so a grasp missed here may be the arm&apos;s own error rather than the fruit&apos;s. Stopped instead of trying again: sort the simulated table with the simulated controller, or the real table with a real camera</source>
        <translation>仿真台面不跟随真实机械臂：它只知道外部控制板报告的脉冲，而不知道其舵机的实际位置，因此这里抓取失败可能是机械臂自身的误差，而非水果的原因。已停止，不再重试：请用仿真控制器分拣仿真台面，或用真实相机分拣真实台面</translation>
    </message>
    <message>
        <source>simulation: %1</source>
        <translation>仿真：%1</translation>
    </message>
    <message>
        <source>%1 fruit dropped on the table%2</source>
        <translation>已向台面投放 %1 个水果%2</translation>
    </message>
    <message>
        <source> (no room for more where the arm can grasp steeply and reach a bin: sort or take some away)</source>
        <translation>（机械臂能陡角度抓取并能够到料箱的区域已无空位：请分拣或拿走一些）</translation>
    </message>
    <message>
        <source>%1 fruit dropped on the table</source>
        <translation>已向台面投放 %1 个水果</translation>
    </message>
    <message>
        <source>simulation: the run&apos;s next %1 fruit find no room on the table: nowhere on it can the arm grasp steeply and reach a bin (check the cell file&apos;s servo limits, bins and base)</source>
        <translation>仿真：本次运行接下来的 %1 个水果在台面上无处可放：台面上没有机械臂能陡角度抓取并能够到料箱的位置（请检查单元文件中的舵机限位、料箱和底座）</translation>
    </message>
    <message>
        <source>simulation: the operator took away %1 fruit the arm left</source>
        <translation>仿真：操作员拿走了机械臂留下的 %1 个水果</translation>
    </message>
</context>
<context>
    <name>CellWorld</name>
    <message>
        <source>the claw already holds a fruit</source>
        <translation>夹爪已夹着一个水果</translation>
    </message>
    <message>
        <source>the claw closed on nothing</source>
        <translation>夹爪闭合时没有夹到东西</translation>
    </message>
    <message>
        <source>the fruit (%1 mm) is wider than the open claw (%2 mm)</source>
        <translation>水果（%1 mm）比张开的夹爪（%2 mm）还宽</translation>
    </message>
    <message>
        <source>a jaw landed on the fruit: %1 mm off across the claw, %2 mm allowed</source>
        <translation>一侧夹片落在水果上：横向偏离夹爪 %1 mm，允许 %2 mm</translation>
    </message>
    <message>
        <source>the pads closed %1 mm off the fruit&apos;s centre along the arm (%2 mm allowed)</source>
        <translation>夹垫沿机械臂方向在偏离水果中心 %1 mm 处闭合（允许 %2 mm）</translation>
    </message>
    <message>
        <source>the pads closed %1 mm below the fruit&apos;s equator (%2 mm allowed)</source>
        <translation>夹垫在水果赤道下方 %1 mm 处闭合（允许 %2 mm）</translation>
    </message>
    <message>
        <source>the pads closed %1 mm above the fruit&apos;s equator (%2 mm allowed)</source>
        <translation>夹垫在水果赤道上方 %1 mm 处闭合（允许 %2 mm）</translation>
    </message>
    <message>
        <source>the claw held nothing</source>
        <translation>夹爪中没有东西</translation>
    </message>
    <message>
        <source>the fruit fell outside every bin</source>
        <translation>水果落在所有料箱之外</translation>
    </message>
    <message>
        <source>the fruit fell outside every bin (let go at %1 mm/s, it landed at (%2, %3) mm)</source>
        <translation>水果落在所有料箱之外（以 %1 mm/s 松开，落在 (%2, %3) mm）</translation>
    </message>
</context>
<context>
    <name>Colour</name>
    <message>
        <source>colour class bounds must be numbers</source>
        <translation>颜色类别的边界必须是数字</translation>
    </message>
    <message>
        <source>colour class bounds must rise from red to green, between 0 and 200 deg</source>
        <translation>颜色类别的边界必须从红到绿递增，且在 0 到 200 deg 之间</translation>
    </message>
    <message>
        <source>the least chroma of a counted colour must be between 0 and 100</source>
        <translation>计入颜色的最小彩度必须在 0 到 100 之间</translation>
    </message>
    <message>
        <source>a definite break must be a share between 0 and 0.10</source>
        <translation>明显转色的占比必须在 0 到 0.10 之间</translation>
    </message>
    <message>
        <source>the table&apos;s calibrated colour must be linear sRGB in (0, 1]</source>
        <translation>台面的标定颜色必须是 (0, 1] 内的线性 sRGB</translation>
    </message>
    <message>
        <source>the table colour drift warning must be above 0 Delta E</source>
        <translation>台面颜色漂移警告阈值必须大于 0 Delta E</translation>
    </message>
    <message>
        <source>every colour class needs a name</source>
        <translation>每个颜色类别都需要名称</translation>
    </message>
    <message>
        <source>the grey card&apos;s rectangle must lie in the picture, at least 4 x 4 pixels</source>
        <translation>灰卡的矩形必须在画面内，至少 4 x 4 像素</translation>
    </message>
    <message>
        <source>the grey card&apos;s rectangle leaves the picture: set it again</source>
        <translation>灰卡的矩形超出画面：请重新设定</translation>
    </message>
    <message>
        <source>the grey card is clipped (too dark or too bright): check the exposure</source>
        <translation>灰卡过暗或过亮（被截断）：请检查曝光</translation>
    </message>
    <message>
        <source>the grey card is not clear (something lies on it, or it was moved): the table&apos;s colour is used meanwhile</source>
        <translation>灰卡被遮挡（上面有东西，或被移动了）：暂时改用桌面的颜色</translation>
    </message>
    <message>
        <source>the grey card is black (a channel at 0): check the exposure</source>
        <translation>灰卡是黑的（某通道为 0）：请检查曝光</translation>
    </message>
    <message>
        <source>the grey card&apos;s rectangle shows the table&apos;s own colour (the card was moved, or it is of the table&apos;s grey): the table balances; lay the card back, or use one that stands out from the table</source>
        <translation>灰卡的矩形里是桌面本身的颜色（灰卡被移动了，或与桌面同样灰）：改用桌面校正；请放回灰卡，或换一张与桌面有区别的灰卡</translation>
    </message>
</context>
<context>
    <name>ControllerFactory</name>
    <message>
        <source>simulated SSC-32 in this process (the servos&apos; static error included)</source>
        <translation>本进程内的仿真 SSC-32（含舵机静态误差）</translation>
    </message>
    <message>
        <source>Lynxmotion SSC-32 / SSC-32U on a serial port</source>
        <translation>串口上的 Lynxmotion SSC-32 / SSC-32U</translation>
    </message>
    <message>
        <source>Hiwonder / LewanSoul LSC board (LSC-6, LSC-16, xArm) on a serial port</source>
        <translation>串口上的 Hiwonder / LewanSoul LSC 控制板（LSC-6、LSC-16、xArm）</translation>
    </message>
    <message>
        <source>simulated LSC board in this process (moves in real time)</source>
        <translation>本进程内的仿真 LSC 控制板（实时运动）</translation>
    </message>
    <message>
        <source>no controller kind &apos;%1&apos;: the kinds are %2</source>
        <translation>没有“%1”类控制器：可用类型为 %2</translation>
    </message>
    <message>
        <source>the %1 controller needs a serial port: name one (/dev/ttyUSB0)</source>
        <translation>%1 控制器需要串口：请指定一个（/dev/ttyUSB0）</translation>
    </message>
    <message>
        <source>the %1 controller could not be built from these settings: check the port and the options</source>
        <translation>无法按这些设置创建 %1 控制器：请检查串口和选项</translation>
    </message>
</context>
<context>
    <name>CycleVerdict</name>
    <message>
        <source>still on the table after %1 attempts</source>
        <translation>尝试 %1 次后仍在台面上</translation>
    </message>
</context>
<context>
    <name>Detector</name>
    <message>
        <source>median aperture must be 0 (off) or an odd number from 3 to 15</source>
        <translation>中值滤波孔径必须为 0（关闭）或 3 到 15 之间的奇数</translation>
    </message>
    <message>
        <source>working width must be at least 160 px</source>
        <translation>工作宽度必须至少为 160 px</translation>
    </message>
    <message>
        <source>minimum solidity, ellipticity and round solidity must be in (0, 1]</source>
        <translation>最小实心度、椭圆度和圆形实心度必须在 (0, 1] 内</translation>
    </message>
    <message>
        <source>the least share of fruit colours must be in [0, 1]</source>
        <translation>水果颜色的最小占比必须在 [0, 1] 内</translation>
    </message>
    <message>
        <source>fruit colour &apos;%1&apos;: hues must be in [0, 360] deg and the chroma at least 0</source>
        <translation>水果颜色“%1”：色相必须在 [0, 360] deg 内，且色度至少为 0</translation>
    </message>
    <message>
        <source>the least confidence must be in [0, 1)</source>
        <translation>最低置信度必须在 [0, 1) 内</translation>
    </message>
    <message>
        <source>the largest ellipse residual must be positive</source>
        <translation>最大椭圆残差必须为正</translation>
    </message>
    <message>
        <source>the largest aspect ratio and part-to-disc ratio must be at least 1</source>
        <translation>最大长宽比和分块与圆盘面积比必须至少为 1</translation>
    </message>
    <message>
        <source>minimum colour distance must be in (0, 80] (Delta E)</source>
        <translation>最小颜色距离必须在 (0, 80] 内（Delta E）</translation>
    </message>
    <message>
        <source>diameter fractions must satisfy 0 &lt;= min &lt; max &lt;= 2</source>
        <translation>直径比例必须满足 0 &lt;= min &lt; max &lt;= 2</translation>
    </message>
    <message>
        <source>diameter limits must satisfy 0 &lt;= min &lt; max</source>
        <translation>直径限值必须满足 0 &lt;= min &lt; max</translation>
    </message>
    <message>
        <source>the empty table must be an 8-bit colour (BGR) image</source>
        <translation>空台面必须是 8 位彩色（BGR）图像</translation>
    </message>
    <message>
        <source>the frame is %1 x %2 but the camera model is %3 x %4 (another aspect ratio): use the calibration of this camera mode</source>
        <translation>帧为 %1 x %2，但相机模型为 %3 x %4（宽高比不同）：请使用此相机模式的标定</translation>
    </message>
    <message>
        <source>detection failed on this frame: %1</source>
        <translation>此帧检测失败：%1</translation>
    </message>
    <message>
        <source>the frame is empty (no image data)</source>
        <translation>帧为空（无图像数据）</translation>
    </message>
    <message>
        <source>the frame has one channel: sorting by colour needs a colour (BGR) image</source>
        <translation>帧只有一个通道：按颜色分拣需要彩色（BGR）图像</translation>
    </message>
    <message>
        <source>the frame must be an 8-bit, 3-channel BGR image</source>
        <translation>帧必须是 8 位、3 通道的 BGR 图像</translation>
    </message>
    <message>
        <source>the frame is too small (at least 64 x 48 px)</source>
        <translation>帧太小（至少 64 x 48 px）</translation>
    </message>
    <message>
        <source>detector settings: %1</source>
        <translation>检测器设置：%1</translation>
    </message>
</context>
<context>
    <name>FrameSource</name>
    <message>
        <source>%1: %2</source>
        <translation>%1：%2</translation>
    </message>
    <message>
        <source>%1: cannot open the camera (is it plugged in, and not used by another program?)</source>
        <translation>%1：无法打开相机（是否已插好，且未被其他程序占用？）</translation>
    </message>
    <message>
        <source>%1: cannot open the video (does the file exist, and is it a video OpenCV can decode?)</source>
        <translation>%1：无法打开视频（文件是否存在，且是 OpenCV 能解码的视频？）</translation>
    </message>
    <message>
        <source>exposure, gain and white balance: %1</source>
        <translation>曝光、增益和白平衡：%1</translation>
    </message>
    <message>
        <source>%1 (auto exposure changes an outline&apos;s size and so the grade: light the table steadily)</source>
        <translation>%1（自动曝光会改变轮廓大小，进而改变等级：请为台面提供稳定照明）</translation>
    </message>
    <message>
        <source>%1: the camera stopped delivering frames (unplugged?)</source>
        <translation>%1：相机不再输出帧（已拔出？）</translation>
    </message>
    <message>
        <source>%1: end of the video</source>
        <translation>%1：视频结束</translation>
    </message>
    <message>
        <source>%1: frames are not 8-bit images</source>
        <translation>%1：帧不是 8 位图像</translation>
    </message>
    <message>
        <source>camera %1</source>
        <translation>相机 %1</translation>
    </message>
    <message>
        <source>video %1</source>
        <translation>视频 %1</translation>
    </message>
    <message>
        <source>%1: not a folder (does it exist?)</source>
        <translation>%1：不是文件夹（是否存在？）</translation>
    </message>
    <message>
        <source>%1: cannot list the folder: %2</source>
        <translation>%1：无法列出文件夹内容：%2</translation>
    </message>
    <message>
        <source>%1: no images (.png, .jpg, .bmp, .tif) in the folder</source>
        <translation>%1：文件夹中没有图像（.png, .jpg, .bmp, .tif）</translation>
    </message>
    <message>
        <source>%1: played every image</source>
        <translation>%1：所有图像已播放完</translation>
    </message>
    <message>
        <source>%1: none of the images can be read (last: %2)</source>
        <translation>%1：所有图像都无法读取（最后一个：%2）</translation>
    </message>
    <message>
        <source>image folder %1</source>
        <translation>图像文件夹 %1</translation>
    </message>
    <message>
        <source>synthetic camera %1 x %2</source>
        <translation>合成相机 %1 x %2</translation>
    </message>
</context>
<context>
    <name>Grade</name>
    <message>
        <source>small</source>
        <translation>小</translation>
    </message>
    <message>
        <source>medium</source>
        <translation>中</translation>
    </message>
    <message>
        <source>large</source>
        <translation>大</translation>
    </message>
</context>
<context>
    <name>GradeTableEditor</name>
    <message>
        <source>any</source>
        <translation>任意</translation>
    </message>
</context>
<context>
    <name>Grading</name>
    <message>
        <source>thresholds G and M must be positive numbers (mm^2)</source>
        <translation>阈值 G 和 M 必须为正数（mm^2）</translation>
    </message>
    <message>
        <source>threshold G must not exceed M</source>
        <translation>阈值 G 不得超过 M</translation>
    </message>
    <message>
        <source>grade table has no grades</source>
        <translation>等级表中没有等级</translation>
    </message>
    <message>
        <source>grade %1 has no name</source>
        <translation>等级 %1 没有名称</translation>
    </message>
    <message>
        <source>grade &apos;%1&apos;: need 0 &lt;= min_mm &lt; max_mm</source>
        <translation>等级“%1”：需要 0 &lt;= min_mm &lt; max_mm</translation>
    </message>
    <message>
        <source>grade &apos;%1&apos;: its bin must be 1 to %2 (the cell&apos;s bins)</source>
        <translation>等级“%1”：其料箱必须为 1 到 %2（分拣单元的料箱）</translation>
    </message>
    <message>
        <source>grade &apos;%1&apos; overlaps grade &apos;%2&apos; (grades must be sorted by size and must not overlap)</source>
        <translation>等级“%1”与等级“%2”重叠（等级必须按尺寸排序且不得重叠）</translation>
    </message>
    <message>
        <source>grade &apos;%1&apos;: its stages must run from green to red (green, breakers, turning, pink, light_red, red)</source>
        <translation>等级“%1”：其成熟阶段必须从绿到红排列（green、breakers、turning、pink、light_red、red）</translation>
    </message>
    <message>
        <source>grade &apos;%1&apos; overlaps grade &apos;%2&apos; (a fruit may be of one grade only: part them by size or by colour)</source>
        <translation>等级“%1”与等级“%2”重叠（一个水果只能属于一个等级：请按尺寸或颜色将它们分开）</translation>
    </message>
    <message>
        <source>grade &apos;%1&apos;: need cci_min &lt; cci_max, one of them given</source>
        <translation>等级“%1”：需要 cci_min &lt; cci_max，且至少给出其中之一</translation>
    </message>
</context>
<context>
    <name>InverseKinematics</name>
    <message>
        <source>up</source>
        <translation>上</translation>
    </message>
    <message>
        <source>down</source>
        <translation>下</translation>
    </message>
    <message>
        <source>reachable: elbow %1, pitch %2 deg (requested %3 deg is out of reach)</source>
        <translation>可达：肘%1，俯仰角 %2 deg（请求的 %3 deg 超出可达范围）</translation>
    </message>
    <message>
        <source>reachable: elbow %1, pitch %2 deg</source>
        <translation>可达：肘%1，俯仰角 %2 deg</translation>
    </message>
    <message>
        <source>invalid target: every coordinate and the pitch must be finite numbers</source>
        <translation>无效目标：每个坐标和俯仰角都必须是有限数值</translation>
    </message>
    <message>
        <source>the arm model is not of the class the closed-form IK solves (see the arm file&apos;s D-H rows)</source>
        <translation>机械臂模型不属于闭式 IK 可求解的类别（见机械臂文件的 D-H 行）</translation>
    </message>
    <message>
        <source>out of reach: the wrist point would be %1 mm from the shoulder, the arm reaches %2 mm</source>
        <translation>超出可达范围：腕点距肩 %1 mm，而机械臂可达 %2 mm</translation>
    </message>
    <message>
        <source>inside the dead zone: the wrist point would be %1 mm from the shoulder, closer than %2 mm</source>
        <translation>位于死区内：腕点距肩 %1 mm，近于 %2 mm</translation>
    </message>
    <message>
        <source>joint limit of joint %1: every solution needs joint %1 outside [%2, %3] deg</source>
        <translation>关节 %1 的限位：每个解都需要关节 %1 超出 [%2, %3] deg</translation>
    </message>
    <message>
        <source> at pitch %1 deg</source>
        <translation>（俯仰角 %1 deg）</translation>
    </message>
    <message>
        <source>; no pitch in [%1, %2] deg reaches it either</source>
        <translation>；[%1, %2] deg 内的任何俯仰角也都无法到达</translation>
    </message>
</context>
<context>
    <name>LoopState</name>
    <message>
        <source>idle</source>
        <translation>空闲</translation>
    </message>
    <message>
        <source>detecting</source>
        <translation>检测中</translation>
    </message>
    <message>
        <source>picking</source>
        <translation>抓取中</translation>
    </message>
    <message>
        <source>placing</source>
        <translation>放置中</translation>
    </message>
    <message>
        <source>homing</source>
        <translation>回位中</translation>
    </message>
    <message>
        <source>paused</source>
        <translation>已暂停</translation>
    </message>
    <message>
        <source>faulted</source>
        <translation>故障</translation>
    </message>
    <message>
        <source>e-stopped</source>
        <translation>已急停</translation>
    </message>
</context>
<context>
    <name>LscBoard</name>
    <message>
        <source>no answer from the LSC board on %1 within %2 ms (to the %3)%4: check power, cable and baud rate (%5; LSC boards run at 9600), then press Connect</source>
        <translation>%1 上的 LSC 控制板在 %2 ms 内无应答（针对 %3）%4：请检查电源、线缆和波特率（%5；LSC 控制板使用 9600），然后按“连接”</translation>
    </message>
    <message>
        <source>, only %1 bytes that are no LSC frame</source>
        <translation>，只收到 %1 个不构成 LSC 数据帧的字节</translation>
    </message>
    <message>
        <source>servo %1 is on channel %2 of the servo map, but LSC boards number their servos from %3 to %4 (1 - 6 on an LSC-6, 1 - 16 on an LSC-16): set the channels in the Cell tab, then press Connect</source>
        <translation>舵机 %1 在舵机映射中位于通道 %2，但 LSC 控制板的舵机编号为 %3 到 %4（LSC-6 上为 1 - 6，LSC-16 上为 1 - 16）：请在“单元”选项卡中设置通道，然后按“连接”</translation>
    </message>
    <message>
        <source>garbage from the controller on %1: a battery answer of %2 bytes; check that the board is an LSC, then press Connect</source>
        <translation>%1 上的控制器返回乱码：电池应答为 %2 字节；请确认控制板是 LSC，然后按“连接”</translation>
    </message>
    <message>
        <source>LSC board on %1 at %2 baud, battery %3 V, %4</source>
        <translation>%1 上的 LSC 控制板，%2 baud，电池 %3 V，%4</translation>
    </message>
    <message>
        <source>positions read back</source>
        <translation>可回读位置</translation>
    </message>
    <message>
        <source>positions not readable (PWM servos): moves are timed</source>
        <translation>无法读取位置（PWM 舵机）：运动按时间估算</translation>
    </message>
    <message>
        <source>garbage from the controller on %1: a malformed position answer; check the board, then press Connect</source>
        <translation>%1 上的控制器返回乱码：位置应答格式错误；请检查控制板，然后按“连接”</translation>
    </message>
    <message>
        <source>the LSC board on %1 did not report servo %2 (id %3): check the servo map&apos;s channels, then press Connect</source>
        <translation>%1 上的 LSC 控制板未报告舵机 %2（ID %3）：请检查舵机映射的通道，然后按“连接”</translation>
    </message>
    <message>
        <source>internal: a checked move did not encode</source>
        <translation>内部错误：已检查的运动无法编码</translation>
    </message>
</context>
<context>
    <name>LscMemoryLink</name>
    <message>
        <source>the in-process LSC board went away: press Connect</source>
        <translation>进程内的 LSC 控制板已消失：请按“连接”</translation>
    </message>
</context>
<context>
    <name>MarkerFinder</name>
    <message>
        <source>no colour frame to look for the marker in</source>
        <translation>没有可用于查找标记球的彩色帧</translation>
    </message>
    <message>
        <source>the marker&apos;s expected place is not known</source>
        <translation>标记球的预期位置未知</translation>
    </message>
    <message>
        <source>the marker&apos;s expected place is outside the image</source>
        <translation>标记球的预期位置在图像之外</translation>
    </message>
    <message>
        <source>: the blue there is not a ball of about %1 px (largest blob %2 px)</source>
        <translation>：该处的蓝色不是约 %1 px 的球（最大色块 %2 px）</translation>
    </message>
    <message>
        <source>marker not found within %1 px of (%2, %3)%4; check that the blue ball is on the gripper, lit, and not hidden by the arm</source>
        <translation>在 (%2, %3) 周围 %1 px 内未找到标记球%4；请检查蓝球是否在夹爪上、有光照且未被机械臂遮挡</translation>
    </message>
    <message>
        <source>two blue balls near the marker&apos;s place: take the other away</source>
        <translation>标记球位置附近有两个蓝球：请拿走另一个</translation>
    </message>
    <message>
        <source>the marker is cut by the image&apos;s border: choose poses further inside</source>
        <translation>标记球被图像边缘截断：请选择更靠内的位姿</translation>
    </message>
</context>
<context>
    <name>PickPlace</name>
    <message>
        <source>sample %1 of %2: %3</source>
        <translation>采样点 %1/%2：%3</translation>
    </message>
    <message>
        <source>the bin must be 1, 2 or 3 (index 0 - 2), not index %1</source>
        <translation>料箱必须为 1、2 或 3（索引 0 - 2），而不是索引 %1</translation>
    </message>
    <message>
        <source>grasp: no pitch in the arm&apos;s range reaches the fruit and the %1 mm above it (at the steepest: %2)</source>
        <translation>抓取：机械臂范围内没有任何俯仰角能同时到达水果及其上方 %1 mm 处（最陡时：%2）</translation>
    </message>
    <message>
        <source>descend: %1</source>
        <translation>下降：%1</translation>
    </message>
    <message>
        <source>lift: %1</source>
        <translation>抬起：%1</translation>
    </message>
    <message>
        <source>move to the bin: %1</source>
        <translation>移到料箱：%1</translation>
    </message>
</context>
<context>
    <name>QObject</name>
    <message>
        <source>No board: %1</source>
        <translation>无标定板：%1</translation>
    </message>
    <message>
        <source>Overlay colour %1, %2, %3 (click to change)</source>
        <translation>叠加颜色 %1, %2, %3（单击更改）</translation>
    </message>
    <message>
        <source>a (mm)</source>
        <translation>a (mm)</translation>
    </message>
    <message>
        <source>d (mm)</source>
        <translation>d (mm)</translation>
    </message>
    <message>
        <source>alpha</source>
        <translation>alpha</translation>
    </message>
    <message>
        <source>offset</source>
        <translation>偏置</translation>
    </message>
    <message>
        <source>min</source>
        <translation>最小</translation>
    </message>
    <message>
        <source>max</source>
        <translation>最大</translation>
    </message>
    <message>
        <source>J1 base</source>
        <translation>J1 底座</translation>
    </message>
    <message>
        <source>J2 shoulder</source>
        <translation>J2 肩</translation>
    </message>
    <message>
        <source>J3 elbow</source>
        <translation>J3 肘</translation>
    </message>
    <message>
        <source>J4 wrist</source>
        <translation>J4 腕</translation>
    </message>
</context>
<context>
    <name>SerialLink</name>
    <message>
        <source>closed</source>
        <translation>已关闭</translation>
    </message>
    <message>
        <source>the serial port %1 went away (%2): check that the controller is plugged in and powered, then press Connect</source>
        <translation>串口 %1 已消失（%2）：请检查控制器是否已插好并通电，然后按“连接”</translation>
    </message>
    <message>
        <source>the serial port %1 failed (%2): check that the controller is plugged in and powered, then press Connect</source>
        <translation>串口 %1 出错（%2）：请检查控制器是否已插好并通电，然后按“连接”</translation>
    </message>
    <message>
        <source>cannot open %1 (%2): check the port name and that you may use it (the dialout group), then press Connect</source>
        <translation>无法打开 %1（%2）：请检查串口名称以及您是否有权使用它（dialout 组），然后按“连接”</translation>
    </message>
    <message>
        <source>the serial line to %1 stopped taking bytes: %2 bytes still unsent after %3 ms (flow control or a hung adapter?); check the cable and the adapter, then press Connect</source>
        <translation>通往 %1 的串行线路不再接收字节：%3 ms 后仍有 %2 字节未发出（流控制或适配器卡死？）；请检查线缆和适配器，然后按“连接”</translation>
    </message>
</context>
<context>
    <name>ServoMap</name>
    <message>
        <source>servo %1: us per degree must be a non-zero number</source>
        <translation>舵机 %1：每度 us 数必须为非零数</translation>
    </message>
    <message>
        <source>servo %1: pulse limits must satisfy 0 &lt;= min &lt; max</source>
        <translation>舵机 %1：脉冲限位必须满足 0 &lt;= min &lt; max</translation>
    </message>
    <message>
        <source>servo %1: angle limits must satisfy min &lt; max</source>
        <translation>舵机 %1：角度限位必须满足 min &lt; max</translation>
    </message>
    <message>
        <source>servo %1: the maximum speed must be positive</source>
        <translation>舵机 %1：最大速度必须为正</translation>
    </message>
    <message>
        <source>servo %1: channel must be 0 - 31</source>
        <translation>舵机 %1：通道必须为 0 - 31</translation>
    </message>
    <message>
        <source>servo %1: the angle is not a number</source>
        <translation>舵机 %1：角度不是数字</translation>
    </message>
    <message>
        <source>servo %1: %2 deg is outside its limits [%3, %4] deg</source>
        <translation>舵机 %1：%2 deg 超出其限位 [%3, %4] deg</translation>
    </message>
    <message>
        <source>servo %1: %2 deg needs %3 us, outside its pulse limits [%4, %5] us</source>
        <translation>舵机 %1：%2 deg 需要 %3 us，超出其脉冲限位 [%4, %5] us</translation>
    </message>
    <message>
        <source>servo %1: pulse %2 us is outside its limits [%3, %4] us</source>
        <translation>舵机 %1：脉冲 %2 us 超出其限位 [%3, %4] us</translation>
    </message>
</context>
<context>
    <name>ServoState</name>
    <message>
        <source>disconnected</source>
        <translation>未连接</translation>
    </message>
    <message>
        <source>connected</source>
        <translation>已连接</translation>
    </message>
    <message>
        <source>enabled</source>
        <translation>已使能</translation>
    </message>
    <message>
        <source>e-stopped</source>
        <translation>已急停</translation>
    </message>
    <message>
        <source>faulted</source>
        <translation>故障</translation>
    </message>
</context>
<context>
    <name>SimulatedBoardCamera</name>
    <message>
        <source>the simulation&apos;s %1 x %2 camera, showing a rendered board that moves</source>
        <translation>仿真的 %1 x %2 相机，显示一块移动的渲染标定板</translation>
    </message>
</context>
<context>
    <name>Ssc32Board</name>
    <message>
        <source>no answer from the controller on %1 within %2 ms (to Q): check power, cable and baud rate (%3), then press Connect</source>
        <translation>%1 上的控制器在 %2 ms 内无应答（针对 Q）：请检查电源、线缆和波特率（%3），然后按“连接”</translation>
    </message>
    <message>
        <source>%1 (answering %2 on %3): check the baud rate (%4) and that the board is an SSC-32, then press Connect</source>
        <translation>%1（%3 上应答 %2 时）：请检查波特率（%4）以及控制板是否为 SSC-32，然后按“连接”</translation>
    </message>
    <message>
        <source>no answer from the controller on %1 within %2 ms (to %3%4): check power, cable and baud rate (%5), then press Connect</source>
        <translation>%1 上的控制器在 %2 ms 内无应答（针对 %3%4）：请检查电源、线缆和波特率（%5），然后按“连接”</translation>
    </message>
    <message>
        <source>, a partial answer came</source>
        <translation>，只收到部分应答</translation>
    </message>
    <message>
        <source>internal: a checked move did not encode</source>
        <translation>内部错误：已检查的运动无法编码</translation>
    </message>
    <message>
        <source>the serial thread keeps its priority (not raised)</source>
        <translation>串口线程保持原优先级（未提升）</translation>
    </message>
    <message>
        <source>the serial thread keeps its priority (%1)</source>
        <translation>串口线程保持原优先级（%1）</translation>
    </message>
    <message>
        <source>the serial thread runs at nice -5</source>
        <translation>串口线程以 nice -5 运行</translation>
    </message>
    <message>
        <source>%1 on %2 at %3 baud</source>
        <translation>%2 上的 %1，%3 baud</translation>
    </message>
</context>
<context>
    <name>Step</name>
    <message>
        <source>approach</source>
        <translation>接近</translation>
    </message>
    <message>
        <source>descend</source>
        <translation>下降</translation>
    </message>
    <message>
        <source>close gripper</source>
        <translation>闭合夹爪</translation>
    </message>
    <message>
        <source>lift</source>
        <translation>抬起</translation>
    </message>
    <message>
        <source>move to the bin</source>
        <translation>移到料箱</translation>
    </message>
    <message>
        <source>release</source>
        <translation>松开</translation>
    </message>
    <message>
        <source>return to wait</source>
        <translation>返回等待位姿</translation>
    </message>
</context>
<context>
    <name>TablePose</name>
    <message>
        <source>the board&apos;s corners are incomplete</source>
        <translation>标定板的角点不完整</translation>
    </message>
    <message>
        <source>the board&apos;s columns run up and down the image: turn the board so that its long side runs left to right</source>
        <translation>标定板的列沿图像上下延伸：请转动标定板，使其长边从左到右</translation>
    </message>
    <message>
        <source>pose estimation failed: %1</source>
        <translation>位姿估计失败：%1</translation>
    </message>
    <message>
        <source>pose estimation failed: the corners do not fit the board</source>
        <translation>位姿估计失败：角点与标定板不符</translation>
    </message>
    <message>
        <source>the board appears to face away from the camera</source>
        <translation>标定板似乎背对相机</translation>
    </message>
</context>
<context>
    <name>TargetPicker</name>
    <message>
        <source>partial</source>
        <translation>不完整</translation>
    </message>
    <message>
        <source>too_small</source>
        <translation>过小</translation>
    </message>
    <message>
        <source>too_large</source>
        <translation>过大</translation>
    </message>
    <message>
        <source>merged</source>
        <translation>粘连</translation>
    </message>
    <message>
        <source>not_round</source>
        <translation>不圆</translation>
    </message>
    <message>
        <source>not_fruit</source>
        <translation>非水果</translation>
    </message>
    <message>
        <source>low_confidence</source>
        <translation>置信度低</translation>
    </message>
    <message>
        <source>outside every grade (%1 mm): take it away, or widen the grade table to sort it</source>
        <translation>超出所有等级（%1 mm）：请将其拿走，或放宽等级表以分拣它</translation>
    </message>
    <message>
        <source>no grasp height tried</source>
        <translation>未尝试任何抓取高度</translation>
    </message>
    <message>
        <source>cannot be reached: %1</source>
        <translation>无法到达：%1</translation>
    </message>
    <message>
        <source>, </source>
        <translation>、</translation>
    </message>
    <message>
        <source>flagged (%1): its size or place cannot be trusted; separate it from its neighbours or take it away by hand</source>
        <translation>已标记（%1）：其尺寸或位置不可信；请将其与相邻水果分开，或用手拿走</translation>
    </message>
    <message>
        <source>the fruit left the view after a failed grasp</source>
        <translation>抓取失败后水果离开了视野</translation>
    </message>
    <message>
        <source>not located</source>
        <translation>未定位</translation>
    </message>
    <message>
        <source>after a failed grasp the fruit is no longer taken: %1</source>
        <translation>抓取失败后不再抓取该水果：%1</translation>
    </message>
    <message>
        <source>outside every grade (widen the grade table to sort them)</source>
        <translation>超出所有等级（放宽等级表以分拣它们）</translation>
    </message>
    <message>
        <source>given up (out of reach, or not held after every attempt)</source>
        <translation>已放弃（超出可达范围，或每次尝试都没夹住）</translation>
    </message>
</context>
<context>
    <name>sorter::ArmCalibrationWorker</name>
    <message>
        <source>cancelled</source>
        <translation>已取消</translation>
    </message>
    <message>
        <source>the arm is not enabled (%1): enable it, then start again</source>
        <translation>机械臂未使能（%1）：请使能后重新开始</translation>
    </message>
    <message>
        <source>the controller did not report the end of a move</source>
        <translation>控制器未报告运动结束</translation>
    </message>
    <message>
        <source>stopped (E-STOP)</source>
        <translation>已停止（急停）</translation>
    </message>
    <message>
        <source>the camera gave no frame</source>
        <translation>相机未提供帧</translation>
    </message>
</context>
<context>
    <name>sorter::BoardController</name>
    <message>
        <source>servo %1 reads %2 us on %3, outside its limits [%4, %5] us: check the servo map and the board, then press Connect</source>
        <translation>%3 上的舵机 %1 读数为 %2 us，超出其限位 [%4, %5] us：请检查舵机映射和控制板，然后按“连接”</translation>
    </message>
    <message>
        <source>the servo map is unusable: %1</source>
        <translation>舵机映射不可用：%1</translation>
    </message>
    <message>
        <source>. %1 generates no pulse yet: Enable moves it to the waiting pose at the servos&apos; own speed, one at a time; keep clear of the arm</source>
        <translation>。%1 尚未输出脉冲：“使能”会以舵机自身的速度将其移到等待位姿（逐个进行）；请远离机械臂</translation>
    </message>
    <message>
        <source>. %1 generate no pulse yet: Enable moves them to the waiting pose at the servos&apos; own speed, one at a time; keep clear of the arm</source>
        <translation>。%1 尚未输出脉冲：“使能”会以舵机自身的速度将它们逐个移到等待位姿；请远离机械臂</translation>
    </message>
    <message>
        <source>disconnected from %1</source>
        <translation>已从 %1 断开</translation>
    </message>
    <message>
        <source>enable: servo %1 would be held at %2 us, outside the board&apos;s %3 - %4 us: check the servo map&apos;s rest pulses, then press Connect</source>
        <translation>使能：舵机 %1 将保持在 %2 us，超出控制板的 %3 - %4 us：请检查舵机映射的静止脉冲，然后按“连接”</translation>
    </message>
    <message>
        <source>enabled on %1</source>
        <translation>已在 %1 上使能</translation>
    </message>
    <message>
        <source>enabled on %1; %2 started at the waiting pose</source>
        <translation>已在 %1 上使能；%2 已在等待位姿启动</translation>
    </message>
    <message>
        <source>enable: servo %1 was sent %2 us on its own, but the board on %3 still reports %4 us after %5 ms: check the board and its firmware, then press Connect</source>
        <translation>使能：已单独向舵机 %1 发送 %2 us，但 %5 ms 后 %3 上的控制板仍报告 %4 us：请检查控制板及其固件，然后按“连接”</translation>
    </message>
    <message>
        <source>disabled: motion refused until re-armed (Re-arm, or Enable in Connection)</source>
        <translation>已禁用：重新使能前拒绝运动（“重新使能”，或“连接”中的“使能”）</translation>
    </message>
    <message>
        <source>e-stop could not reach the controller: </source>
        <translation>急停无法送达控制器：</translation>
    </message>
    <message>
        <source>e-stop: the hold could not be sent: </source>
        <translation>急停：无法发送保持指令：</translation>
    </message>
    <message>
        <source>e-stop sent, but the positions could not be read back: </source>
        <translation>急停已发送，但无法回读位置：</translation>
    </message>
    <message>
        <source>E-STOP: motion cancelled, the servos hold where they are; motion is refused until re-armed</source>
        <translation>急停：运动已取消，舵机保持在当前位置；重新使能前拒绝运动</translation>
    </message>
    <message>
        <source>stopped by the e-stop</source>
        <translation>已被急停停止</translation>
    </message>
    <message>
        <source>the controller on %1 still reports motion %2 ms after the move should have ended: check for a stalled servo, then press Connect</source>
        <translation>运动本应结束 %2 ms 后，%1 上的控制器仍报告在运动：请检查是否有舵机堵转，然后按“连接”</translation>
    </message>
    <message>
        <source>servo %1 reads back %2 us after the move, but %3 us was commanded: the board did not take the command; check the board and its firmware, then press Connect</source>
        <translation>运动后舵机 %1 回读为 %2 us，但指令为 %3 us：控制板未执行该指令；请检查控制板及其固件，然后按“连接”</translation>
    </message>
</context>
<context>
    <name>sorter::CalibrationWorker</name>
    <message>
        <source>camera: %1; check the device or path in Connection, or close whatever else uses it</source>
        <translation>相机：%1；请检查“连接”中的设备或路径，或关闭占用它的其他程序</translation>
    </message>
    <message>
        <source>the video has ended; it starts again from the first frame</source>
        <translation>视频已结束；从第一帧重新开始</translation>
    </message>
    <message>
        <source>camera: %1</source>
        <translation>相机：%1</translation>
    </message>
    <message>
        <source>No board on the table: %1</source>
        <translation>台面上没有标定板：%1</translation>
    </message>
    <message>
        <source>Not saved: %1</source>
        <translation>未保存：%1</translation>
    </message>
    <message>
        <source>Saved, but it does not read back: %1</source>
        <translation>已保存，但无法读回：%1</translation>
    </message>
</context>
<context>
    <name>sorter::Cell</name>
    <message>
        <source>servo controller %1: %2</source>
        <translation>舵机控制器%1：%2</translation>
    </message>
    <message>
        <source>start refused: the arm&apos;s calibration is running</source>
        <translation>拒绝开始：机械臂标定正在进行</translation>
    </message>
    <message>
        <source>start refused: %1</source>
        <translation>拒绝开始：%1</translation>
    </message>
    <message>
        <source>no records are kept: start with a records file</source>
        <translation>不保存记录：请使用记录文件启动</translation>
    </message>
    <message>
        <source>servo controller: connecting to %1 at %2 baud (%3)</source>
        <translation>舵机控制器：正在连接 %1，%2 baud（%3）</translation>
    </message>
    <message>
        <source>jog refused: the arm&apos;s calibration is running</source>
        <translation>拒绝点动：机械臂标定正在进行</translation>
    </message>
    <message>
        <source>jog refused: the loop is %1</source>
        <translation>拒绝点动：循环当前为%1</translation>
    </message>
    <message>
        <source>jog refused: %1</source>
        <translation>拒绝点动：%1</translation>
    </message>
    <message>
        <source>stop sorting first: the arm&apos;s calibration moves the arm</source>
        <translation>请先停止分拣：机械臂标定会移动机械臂</translation>
    </message>
    <message>
        <source>the arm&apos;s calibration is already running</source>
        <translation>机械臂标定已在进行</translation>
    </message>
    <message>
        <source>enable the arm first (it is %1)</source>
        <translation>请先使能机械臂（当前为%1）</translation>
    </message>
    <message>
        <source>the synthetic camera sees only the simulated arm: choose the simulated controller, or a real camera</source>
        <translation>合成相机只能看到仿真机械臂：请选择仿真控制器，或使用真实相机</translation>
    </message>
    <message>
        <source>calibrate the camera first (the wizard, then its table pose): the arm is measured through it</source>
        <translation>请先标定相机（先用向导，再做台面位姿）：机械臂要通过相机测量</translation>
    </message>
    <message>
        <source>the arm&apos;s calibration needs a live camera, not a recording</source>
        <translation>机械臂标定需要实时相机，而非录像</translation>
    </message>
    <message>
        <source>stop sorting first: the calibration wizard needs the camera</source>
        <translation>请先停止分拣：标定向导需要使用相机</translation>
    </message>
    <message>
        <source>the arm&apos;s calibration is running: wait for it to end</source>
        <translation>机械臂标定正在进行：请等待其结束</translation>
    </message>
    <message>
        <source>stop sorting first: sources change only while the loop is idle</source>
        <translation>请先停止分拣：仅在循环空闲时才能更改来源</translation>
    </message>
    <message>
        <source>the synthetic camera comes back only with a new start of sorter (the simulated table cannot be restored under way)</source>
        <translation>合成相机只有在重新启动 sorter 后才能恢复（运行中无法还原仿真台面）</translation>
    </message>
    <message>
        <source>give the camera device (0, /dev/video0) or the video file</source>
        <translation>请指定相机设备（0、/dev/video0）或视频文件</translation>
    </message>
    <message>
        <source>give the image folder</source>
        <translation>请指定图像文件夹</translation>
    </message>
    <message>
        <source>no servo controller of kind &apos;%1&apos;</source>
        <translation>没有“%1”类舵机控制器</translation>
    </message>
    <message>
        <source>name the serial port of the %1 (/dev/ttyUSB0, /dev/serial/by-id/..., or the path servo-sim printed)</source>
        <translation>请指定 %1 的串口（/dev/ttyUSB0、/dev/serial/by-id/...，或 servo-sim 打印的路径）</translation>
    </message>
    <message>
        <source>there is no %1: check the name, and that the board is plugged in and powered</source>
        <translation>不存在 %1：请检查名称，以及控制板是否已插好并通电</translation>
    </message>
    <message>
        <source>stop sorting first: the cell changes only while the loop is idle</source>
        <translation>请先停止分拣：仅在循环空闲时才能更改单元</translation>
    </message>
    <message>
        <source>controller not changed: %1</source>
        <translation>控制器未更改：%1</translation>
    </message>
    <message>
        <source>the loop started before the change could be made; stop it and try again</source>
        <translation>更改完成前循环已启动；请停止循环后重试</translation>
    </message>
</context>
<context>
    <name>sorter::Documents</name>
    <message>
        <source>the folder %1 cannot be made; check its permissions</source>
        <translation>无法创建文件夹 %1；请检查其权限</translation>
    </message>
</context>
<context>
    <name>sorter::JogSolver</name>
    <message>
        <source>Refused: %1</source>
        <translation>已拒绝：%1</translation>
    </message>
    <message>
        <source>Reached at pitch %1 deg (the asked pitch is out of reach)</source>
        <translation>以俯仰角 %1 deg 到达（所要求的俯仰角超出可达范围）</translation>
    </message>
</context>
<context>
    <name>sorter::LineSender</name>
    <message>
        <source>%1; the records wait in this cell&apos;s file (%2 so far) and are sent when it is back</source>
        <translation>%1；记录暂存于本单元的文件中（目前 %2 条），待其恢复后发送</translation>
    </message>
    <message>
        <source>the line server %1 takes records again: those that waited are sent</source>
        <translation>产线服务器 %1 已恢复接收记录：等待中的记录已发送</translation>
    </message>
</context>
<context>
    <name>sorter::RecordKeeper</name>
    <message>
        <source>records cannot be kept in %1: %2. Sorting waits until they can: free the disk or choose another records file (sorter --records FILE).</source>
        <translation>无法在 %1 中保存记录：%2。分拣将等待，直到可以保存：请释放磁盘空间或选择其他记录文件（sorter --records FILE）。</translation>
    </message>
    <message>
        <source>records: %1</source>
        <translation>记录：%1</translation>
    </message>
    <message>
        <source>a record could not be written to %1: %2. Sorting pauses; %3 record(s) are kept and will be written first. Free the disk or make the folder writable, then Start.</source>
        <translation>无法将记录写入 %1：%2。分拣暂停；%3 条记录已保留，将优先写入。请释放磁盘空间或使文件夹可写，然后按“开始”。</translation>
    </message>
    <message>
        <source>records are not kept (no records file is open); %1 record(s) wait in memory</source>
        <translation>未保存记录（未打开记录文件）；%1 条记录在内存中等待</translation>
    </message>
    <message>
        <source>records: written again to %1</source>
        <translation>记录：已恢复写入 %1</translation>
    </message>
    <message>
        <source>lot %1 opened: %2</source>
        <translation>批次 %1 已开启：%2</translation>
    </message>
    <message>
        <source>the lot was not opened: %1</source>
        <translation>批次未开启：%1</translation>
    </message>
    <message>
        <source>lot %1 closed; records go to the day&apos;s lot until another is opened</source>
        <translation>批次 %1 已关闭；开启另一批次前，记录记入当日批次</translation>
    </message>
    <message>
        <source>the lot was not closed: %1</source>
        <translation>批次未关闭：%1</translation>
    </message>
</context>
<context>
    <name>sorter::ServoController</name>
    <message>
        <source>enable refused: the controller is %1; %2</source>
        <translation>拒绝使能：控制器当前为%1；%2</translation>
    </message>
    <message>
        <source>already enabled</source>
        <translation>已经使能</translation>
    </message>
    <message>
        <source>Connect first</source>
        <translation>请先按“连接”</translation>
    </message>
    <message>
        <source>motion refused: the arm is e-stopped; clear the cause, then Enable</source>
        <translation>拒绝运动：机械臂已急停；请排除原因，然后按“使能”</translation>
    </message>
    <message>
        <source>motion refused: the controller is not enabled; press Enable</source>
        <translation>拒绝运动：控制器未使能；请按“使能”</translation>
    </message>
    <message>
        <source>motion refused: no controller is connected; Connect first</source>
        <translation>拒绝运动：未连接控制器；请先按“连接”</translation>
    </message>
    <message>
        <source>motion refused: the controller faulted (%1); press Connect</source>
        <translation>拒绝运动：控制器故障（%1）；请按“连接”</translation>
    </message>
    <message>
        <source>motion refused: the move has no segments</source>
        <translation>拒绝运动：该运动没有分段</translation>
    </message>
    <message>
        <source>motion refused: segment %1 lasts %2 ms; it must be 1 - 65535</source>
        <translation>拒绝运动：分段 %1 持续 %2 ms；必须为 1 - 65535</translation>
    </message>
    <message>
        <source>motion refused: segment %1: %2</source>
        <translation>拒绝运动：分段 %1：%2</translation>
    </message>
    <message>
        <source>motion refused: segment %1 sends %2 us; the board takes %3 - %4 us</source>
        <translation>拒绝运动：分段 %1 发送 %2 us；控制板接受 %3 - %4 us</translation>
    </message>
</context>
<context>
    <name>sorter::SimulatedServoController</name>
    <message>
        <source>the controller was reconnected during the move</source>
        <translation>运动期间控制器被重新连接</translation>
    </message>
    <message>
        <source>simulated SSC-32 (%1 servos, static error up to %2 deg)</source>
        <translation>仿真 SSC-32（%1 个舵机，静态误差最大 %2 deg）</translation>
    </message>
    <message>
        <source>the controller was disconnected during the move</source>
        <translation>运动期间控制器被断开</translation>
    </message>
    <message>
        <source>disconnected from the simulation</source>
        <translation>已与仿真断开</translation>
    </message>
    <message>
        <source>enabled (simulation)</source>
        <translation>已使能（仿真）</translation>
    </message>
    <message>
        <source>the controller was disabled during the move</source>
        <translation>运动期间控制器被禁用</translation>
    </message>
    <message>
        <source>disabled: motion refused until re-armed (Re-arm, or Enable in Connection)</source>
        <translation>已禁用：重新使能前拒绝运动（“重新使能”，或“连接”中的“使能”）</translation>
    </message>
    <message>
        <source>E-STOP: motion cancelled, the servos hold where they are; motion is refused until re-armed</source>
        <translation>急停：运动已取消，舵机保持在当前位置；重新使能前拒绝运动</translation>
    </message>
    <message>
        <source>stopped by the e-stop</source>
        <translation>已被急停停止</translation>
    </message>
</context>
<context>
    <name>sorter::SortingLoop</name>
    <message>
        <source>resumed</source>
        <translation>已继续</translation>
    </message>
    <message>
        <source>start refused: the loop is %1</source>
        <translation>拒绝开始：循环当前为%1</translation>
    </message>
    <message>
        <source>start refused: %1</source>
        <translation>拒绝开始：%1</translation>
    </message>
    <message>
        <source>start refused: the camera is not calibrated, so fruit can be neither measured in mm nor located on the table; calibrate it (Calibrate camera...) or load a calibration</source>
        <translation>拒绝开始：相机未标定，因此既无法以 mm 测量水果，也无法在台面上定位水果；请标定相机（“标定相机…”）或加载标定</translation>
    </message>
    <message>
        <source>start refused: the arm is %1; connect and enable it first</source>
        <translation>拒绝开始：机械臂当前为%1；请先连接并使能</translation>
    </message>
    <message>
        <source>start refused: the settings are unusable: %1</source>
        <translation>拒绝开始：设置不可用：%1</translation>
    </message>
    <message>
        <source>the camera cannot be opened: %1</source>
        <translation>无法打开相机：%1</translation>
    </message>
    <message>
        <source>stopped while paused; the arm holds where it is</source>
        <translation>在暂停中停止；机械臂保持在当前位置</translation>
    </message>
    <message>
        <source>stopping after this cycle</source>
        <translation>本周期结束后停止</translation>
    </message>
    <message>
        <source>E-STOP: sorting stopped; clear the cell, then Re-arm</source>
        <translation>急停：分拣已停止；请清空分拣单元，然后按“重新使能”</translation>
    </message>
    <message>
        <source>the fruit in the claw was put back on the table</source>
        <translation>夹爪中的水果已放回台面</translation>
    </message>
    <message>
        <source>re-armed</source>
        <translation>已重新使能</translation>
    </message>
    <message>
        <source>re-arm: the arm is %1; reconnect it first</source>
        <translation>重新使能：机械臂当前为%1；请先重新连接</translation>
    </message>
    <message>
        <source>the camera can be changed only while idle</source>
        <translation>仅在空闲时才能更换相机</translation>
    </message>
    <message>
        <source>the camera is not calibrated: fruit are shown in pixels and cannot be sorted until it is (Calibrate camera..., or load a calibration)</source>
        <translation>相机未标定：水果以像素显示，标定前无法分拣（“标定相机…”，或加载标定）</translation>
    </message>
    <message>
        <source>camera: %1; check the device or path</source>
        <translation>相机：%1；请检查设备或路径</translation>
    </message>
    <message>
        <source>camera changed</source>
        <translation>相机已更换</translation>
    </message>
    <message>
        <source>controller changed</source>
        <translation>控制器已更换</translation>
    </message>
    <message>
        <source>the arm now runs on the new cell</source>
        <translation>机械臂现已使用新单元</translation>
    </message>
    <message>
        <source>camera model: fc = (%1, %2) px, %3 mm above the table</source>
        <translation>相机模型：fc = (%1, %2) px，台面上方 %3 mm</translation>
    </message>
    <message>
        <source>camera: %1</source>
        <translation>相机：%1</translation>
    </message>
    <message>
        <source>camera: %1, %2</source>
        <translation>相机：%1，%2</translation>
    </message>
    <message>
        <source>the camera stopped: %1 (%2); reconnect it</source>
        <translation>相机已停止：%1（%2）；请重新连接</translation>
    </message>
    <message>
        <source>the frame cannot be processed: %1</source>
        <translation>无法处理该帧：%1</translation>
    </message>
    <message>
        <source>empty table not used: %1</source>
        <translation>未使用空台面：%1</translation>
    </message>
    <message>
        <source>learned the empty table (%1 x %2, from still frames with no fruit); fruit are now measured against it, and it is refreshed while the table is clear</source>
        <translation>已学习空台面（%1 x %2，取自无水果的静止帧）；现以其为基准测量水果，并在台面无水果时更新</translation>
    </message>
    <message>
        <source>the calibration wizard reads the camera; the live view waits</source>
        <translation>标定向导正在读取相机；实时视图暂停</translation>
    </message>
    <message>
        <source>camera back from the calibration wizard</source>
        <translation>标定向导已归还相机</translation>
    </message>
    <message>
        <source>; left on the table for the operator to take away: </source>
        <translation>；留在台面上由操作员拿走：</translation>
    </message>
    <message>
        <source>stopped: %1</source>
        <translation>已停止：%1</translation>
    </message>
    <message>
        <source>done: every fruit of the run has been handled</source>
        <translation>完成：本次运行的所有水果都已处理</translation>
    </message>
    <message>
        <source>nothing left to pick on the table</source>
        <translation>台面上已无可抓取的水果</translation>
    </message>
    <message>
        <source>target: %1 fruit at (%2, %3) mm%4</source>
        <translation>目标：%1 水果，位于 (%2, %3) mm%4</translation>
    </message>
    <message>
        <source>, attempt %1</source>
        <translation>，第 %1 次尝试</translation>
    </message>
    <message>
        <source>skipped the fruit at (%1, %2) mm: %3</source>
        <translation>已跳过位于 (%1, %2) mm 的水果：%3</translation>
    </message>
    <message>
        <source>E-STOP: the move was stopped; clear the cell, then Re-arm</source>
        <translation>急停：运动已停止；请清空分拣单元，然后按“重新使能”</translation>
    </message>
    <message>
        <source>the arm failed: %1</source>
        <translation>机械臂出错：%1</translation>
    </message>
    <message>
        <source>one fruit done</source>
        <translation>已完成一个水果</translation>
    </message>
    <message>
        <source>stopped</source>
        <translation>已停止</translation>
    </message>
    <message>
        <source>paused after &apos;%1&apos;; Start resumes</source>
        <translation>在“%1”后暂停；按“开始”继续</translation>
    </message>
    <message>
        <source>grasp height correction now %1 mm (the retry at that height held the fruit)</source>
        <translation>抓取高度修正现为 %1 mm（在该高度重试时夹住了水果）</translation>
    </message>
    <message>
        <source>the grasp missed the fruit at (%1, %2) mm; %3</source>
        <translation>未抓到位于 (%1, %2) mm 的水果；%3</translation>
    </message>
    <message>
        <source>the grasp missed the fruit at (%1, %2) mm; trying again</source>
        <translation>未抓到位于 (%1, %2) mm 的水果；正在重试</translation>
    </message>
    <message>
        <source>fruit at (%1, %2) mm left: %3</source>
        <translation>位于 (%1, %2) mm 的水果被留下：%3</translation>
    </message>
    <message>
        <source>the arm faulted: %1</source>
        <translation>机械臂故障：%1</translation>
    </message>
    <message>
        <source>cycle over: %1 s of motion, %2 s waited for processing (%3 s in all), lower bound %4 s</source>
        <translation>周期结束：运动 %1 s，等待处理 %2 s（处理共 %3 s），下限 %4 s</translation>
    </message>
    <message>
        <source>the arm stays where it is: %1</source>
        <translation>机械臂保持在当前位置：%1</translation>
    </message>
    <message>
        <source>to the waiting pose for a clear view of the table</source>
        <translation>回到等待姿态，以便看清台面</translation>
    </message>
    <message>
        <source>to the waiting pose: %1</source>
        <translation>回到等待姿态：%1</translation>
    </message>
    <message>
        <source>frame for the next target taken %1 s before the cycle&apos;s end: %2 detections, %3 under the arm&apos;s outline</source>
        <translation>在周期结束前 %1 s 拍摄下一目标的帧：%2 个检测结果，%3 个在机械臂轮廓下</translation>
    </message>
    <message>
        <source>re-arm refused: the arm is still finishing its move; wait for it to stop (or press E-STOP), then Re-arm</source>
        <translation>拒绝重新使能：机械臂仍在完成其运动；请等待其停止（或按急停），然后按“重新使能”</translation>
    </message>
    <message>
        <source>paused; Start resumes</source>
        <translation>已暂停；按“开始”继续</translation>
    </message>
    <message>
        <source>no frame yet: connect the camera first</source>
        <translation>尚无画面：请先连接相机</translation>
    </message>
    <message>
        <source>the table&apos;s colour cannot be read from the frame</source>
        <translation>无法从画面读出台面颜色</translation>
    </message>
    <message>
        <source>the table&apos;s colour is %1 Delta E from its calibrated colour: the light has changed. Colours are balanced from the table; calibrate the table&apos;s colour again if the new light stays</source>
        <translation>台面颜色与标定时相差 %1 Delta E：光照已改变。颜色已按台面做白平衡；若新光照持续，请重新标定台面颜色</translation>
    </message>
    <message>
        <source>the table&apos;s colour is back within %1 Delta E of its calibrated colour</source>
        <translation>台面颜色已回到标定颜色的 %1 Delta E 以内</translation>
    </message>
    <message>
        <source>the grey card is clear again: colours are balanced from it</source>
        <translation>灰卡已无遮挡：颜色按灰卡校正</translation>
    </message>
    <message>
        <source>grey card: %1</source>
        <translation>灰卡：%1</translation>
    </message>
    <message>
        <source>simulation: a grey card lies on the table at (%1, %2) - (%3, %4) mm</source>
        <translation>模拟：桌上放了一张灰卡，位于 (%1, %2) - (%3, %4) mm</translation>
    </message>
    <message>
        <source>simulation: no room for a grey card in a corner of the table: take some fruit away</source>
        <translation>模拟：桌角没有空位放灰卡：请拿走一些果实</translation>
    </message>
    <message>
        <source>the table&apos;s colour is %1 Delta E from its calibrated colour: the light has changed. Colours are balanced from the grey card; calibrate the table&apos;s colour again if the new light stays</source>
        <translation>桌面颜色与校准时相差 %1 Delta E：光线变了。颜色按灰卡校正；如新光线保持不变，请重新校准桌面颜色</translation>
    </message>
    <message>
        <source>the fruit at (%1, %2) mm, recorded as left flagged before the sort stopped, is taken now: the statistics count it once, the records keep both</source>
        <translation>位于 (%1, %2) mm 的果实在分拣停止前已记录为标记留下，现在被取走：统计只计一次，记录保留两条</translation>
    </message>
</context>
<context>
    <name>sorter::Ssc32Controller</name>
    <message>
        <source>settings changed (%1 at %2 baud): Connect to use them</source>
        <translation>设置已更改（%1，%2 baud）：按“连接”以使用</translation>
    </message>
</context>
<context>
    <name>sorter::ui::ArmCalibrationDialog</name>
    <message>
        <source>Locate the arm</source>
        <translation>定位机械臂</translation>
    </message>
    <message>
        <source>Camera</source>
        <translation>相机</translation>
    </message>
    <message>
        <source>Touch-off</source>
        <translation>触碰定位</translation>
    </message>
    <message>
        <source>Enable the arm, then Start (camera) or touch the marks (touch-off).</source>
        <translation>使能机械臂，然后按“开始”（相机）或触碰标记点（触碰定位）。</translation>
    </message>
    <message>
        <source>Joints (deg)</source>
        <translation>关节 (deg)</translation>
    </message>
    <message>
        <source>Marker (px)</source>
        <translation>标记球 (px)</translation>
    </message>
    <message>
        <source>Residual (px)</source>
        <translation>残差 (px)</translation>
    </message>
    <message>
        <source>Held out (mm)</source>
        <translation>留一检验 (mm)</translation>
    </message>
    <message>
        <source>Apply</source>
        <translation>应用</translation>
    </message>
    <message>
        <source>The base&apos;s place and the servos&apos; zeros into the cell in use; the loop takes them at once. Save the cell file in the Cell tab to keep them.</source>
        <translation>将底座位置和舵机零点写入当前单元；循环立即采用。要保留，请在“单元”选项卡中保存单元文件。</translation>
    </message>
    <message>
        <source>The base&apos;s place and the servos&apos; zeros into the cell in use (the loop takes them at once) and into %1.</source>
        <translation>将底座位置和舵机零点写入当前单元（循环立即采用）及 %1。</translation>
    </message>
    <message>
        <source>Close</source>
        <translation>关闭</translation>
    </message>
    <message>
        <source>The camera watches the blue ball on the gripper while the arm moves through poses spread over the working area, at several heights and wrist pitches. From where it sees the ball, the base&apos;s place on the table and the servos&apos; zeros are solved, and each pose is checked against a fit of the others. Keep the table clear of people and things: the arm moves on its own.</source>
        <translation>机械臂在工作区内以多种高度和腕俯仰角移动经过分布各处的位姿，同时相机观察夹爪上的蓝球。根据看到的蓝球位置，求解底座在台面上的位置和舵机零点，并用其余位姿的拟合检验每个位姿。请保持台面上无人无物：机械臂会自行移动。</translation>
    </message>
    <message>
        <source> poses</source>
        <translation> 个位姿</translation>
    </message>
    <message>
        <source>Start</source>
        <translation>开始</translation>
    </message>
    <message>
        <source>Cancel run</source>
        <translation>取消运行</translation>
    </message>
    <message>
        <source>Poses</source>
        <translation>位姿</translation>
    </message>
    <message>
        <source>Mark these points on the table (x, y in the table&apos;s frame, mm). For each: select it, jog the claw&apos;s tip onto it (the jog panel), and press Touched. Four points give the base&apos;s place; eight also the servos&apos; zeros.</source>
        <translation>在台面上标出这些点（台面坐标系中的 x、y，mm）。对每个点：选中它，将夹爪尖端点动到该点上（点动面板），然后按“已触碰”。四个点可求出底座位置；八个点还可求出舵机零点。</translation>
    </message>
    <message>
        <source>Mark (mm)</source>
        <translation>标记点 (mm)</translation>
    </message>
    <message>
        <source>Touched at (deg)</source>
        <translation>触碰时关节角 (deg)</translation>
    </message>
    <message>
        <source>Touched</source>
        <translation>已触碰</translation>
    </message>
    <message>
        <source>The selected mark is under the claw&apos;s tip now</source>
        <translation>所选标记点现在位于夹爪尖端下方</translation>
    </message>
    <message>
        <source>Solve</source>
        <translation>求解</translation>
    </message>
    <message>
        <source>to touch</source>
        <translation>待触碰</translation>
    </message>
    <message>
        <source>%1 of %2 touched%3</source>
        <translation>已触碰 %1/%2%3</translation>
    </message>
    <message>
        <source>: Solve, or touch more</source>
        <translation>：求解，或继续触碰</translation>
    </message>
    <message>
        <source>Select the mark that the tip is on.</source>
        <translation>请选择夹爪尖端所在的标记点。</translation>
    </message>
    <message>
        <source>The arm&apos;s pose is not known (%1): enable the arm and jog it.</source>
        <translation>机械臂位姿未知（%1）：请使能机械臂并点动。</translation>
    </message>
    <message>
        <source>Not started: %1.</source>
        <translation>未开始：%1。</translation>
    </message>
    <message>
        <source>Moving to the first pose...</source>
        <translation>正在移动到第一个位姿…</translation>
    </message>
    <message>
        <source>Pose %1 of %2: %3</source>
        <translation>位姿 %1/%2：%3</translation>
    </message>
    <message>
        <source>Cancelling after the move under way...</source>
        <translation>当前移动完成后取消…</translation>
    </message>
    <message>
        <source>The run ended: %1. Nothing was changed.</source>
        <translation>运行结束：%1。未做任何更改。</translation>
    </message>
    <message>
        <source>Point (mm)</source>
        <translation>点 (mm)</translation>
    </message>
    <message>
        <source>Residual (mm)</source>
        <translation>残差 (mm)</translation>
    </message>
    <message>
        <source>not seen: %1</source>
        <translation>未看到：%1</translation>
    </message>
    <message>
        <source>No calibration: %1</source>
        <translation>无标定结果：%1</translation>
    </message>
    <message>
        <source>Base at x %1, y %2 mm, yaw %3 deg (z %4 mm); zeros of joints 2 - 4: %5, %6, %7 deg. Fit %8 %13 RMS over %9 %14; held out: %10 mm RMS, %11 mm at worst. %12</source>
        <translation>底座位于 x %1、y %2 mm，偏航 %3 deg（z %4 mm）；关节 2 - 4 的零点：%5、%6、%7 deg。拟合 RMS %8 %13（共 %9 %14）；留一检验：RMS %10 mm，最差 %11 mm。%12</translation>
    </message>
    <message>
        <source>mm</source>
        <translation>mm</translation>
    </message>
    <message>
        <source>px</source>
        <translation>px</translation>
    </message>
    <message>
        <source>points</source>
        <translation>个点</translation>
    </message>
    <message>
        <source>poses</source>
        <translation>个位姿</translation>
    </message>
    <message>
        <source>Done. Apply puts it into the cell in use; Close leaves the cell as it was.</source>
        <translation>完成。“应用”将其写入当前单元；“关闭”则保持单元不变。</translation>
    </message>
    <message>
        <source>Not applied: %1.</source>
        <translation>未应用：%1。</translation>
    </message>
    <message>
        <source>Applied: the loop uses it now. Save the cell file in the Cell tab to keep it.</source>
        <translation>已应用：循环现已使用。要保留，请在“单元”选项卡中保存单元文件。</translation>
    </message>
    <message>
        <source>the arm&apos;s calibration applied (held out %1 mm RMS): save the cell file in the Cell tab to keep it</source>
        <translation>机械臂标定已应用（留一检验 RMS %1 mm）：要保留，请在“单元”选项卡中保存单元文件</translation>
    </message>
    <message>
        <source>Applied: the loop uses it now; writing %1...</source>
        <translation>已应用：循环现已使用；正在写入 %1…</translation>
    </message>
    <message>
        <source>Applied, but %1 was not written: %2. Save the cell file in the Cell tab.</source>
        <translation>已应用，但未写入 %1：%2。请在“单元”选项卡中保存单元文件。</translation>
    </message>
    <message>
        <source>the arm&apos;s calibration applied, %1 not written: %2</source>
        <translation>机械臂标定已应用，%1 未写入：%2</translation>
    </message>
    <message>
        <source>Applied and written to %1.</source>
        <translation>已应用并写入 %1。</translation>
    </message>
    <message>
        <source>the arm&apos;s calibration applied (held out %1 mm RMS) and written to %2</source>
        <translation>机械臂标定已应用（留一检验 RMS %1 mm）并已写入 %2</translation>
    </message>
</context>
<context>
    <name>sorter::ui::BoardPage</name>
    <message>
        <source>The chessboard</source>
        <translation>标定板</translation>
    </message>
    <message>
        <source>Count the inner corners (where four squares meet) and measure one square.</source>
        <translation>数出内角点（四个方格相交处）并测量一个方格。</translation>
    </message>
    <message>
        <source>Inner corners across</source>
        <translation>横向内角点</translation>
    </message>
    <message>
        <source>Inner corners down</source>
        <translation>纵向内角点</translation>
    </message>
    <message>
        <source>Square side</source>
        <translation>方格边长</translation>
    </message>
    <message>
        <source>Camera: %1.</source>
        <translation>相机：%1。</translation>
    </message>
</context>
<context>
    <name>sorter::ui::CalibratePage</name>
    <message>
        <source>Calibrate</source>
        <translation>标定</translation>
    </message>
    <message>
        <source>Zhang&apos;s method over the captured views; views that do not fit the others are dropped, with the reason.</source>
        <translation>对采集的视图使用 Zhang 方法；与其他视图不一致的视图将被剔除，并注明原因。</translation>
    </message>
    <message>
        <source>full: k1, k2, p1, p2, k3</source>
        <translation>完整：k1, k2, p1, p2, k3</translation>
    </message>
    <message>
        <source>k1, k2, p1, p2</source>
        <translation>k1, k2, p1, p2</translation>
    </message>
    <message>
        <source>k1, k2</source>
        <translation>k1, k2</translation>
    </message>
    <message>
        <source>k1 only (the paper&apos;s eq. (10))</source>
        <translation>仅 k1（论文的 eq. (10)）</translation>
    </message>
    <message>
        <source>Distortion model</source>
        <translation>畸变模型</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>取消</translation>
    </message>
    <message>
        <source>Cancelling: the solver stops after its current round...</source>
        <translation>正在取消：求解器在当前轮次结束后停止…</translation>
    </message>
    <message>
        <source>Calibrating %1 views...</source>
        <translation>正在标定 %1 个视图…</translation>
    </message>
    <message>
        <source>Cancelled. Capture more views or calibrate again.</source>
        <translation>已取消。请采集更多视图或重新标定。</translation>
    </message>
    <message>
        <source>The calibration failed: %1. Capture more varied views and try again.</source>
        <translation>标定失败：%1。请采集更多样的视图后重试。</translation>
    </message>
    <message>
        <source>
  dropped %1: %2</source>
        <translation>
  已剔除 %1：%2</translation>
    </message>
    <message>
        <source>Done: RMS %1 px over %2 views.%3</source>
        <translation>完成：RMS %1 px，共 %2 个视图。%3</translation>
    </message>
</context>
<context>
    <name>sorter::ui::CalibrationWizard</name>
    <message>
        <source>Camera calibration</source>
        <translation>相机标定</translation>
    </message>
</context>
<context>
    <name>sorter::ui::CapturePage</name>
    <message>
        <source>Capture views</source>
        <translation>采集视图</translation>
    </message>
    <message>
        <source>Show the board all over the image, near and far, tilted each way. Capture when the corners are drawn; auto-capture takes still views that add coverage.</source>
        <translation>让标定板出现在图像各处，远近不同，各方向倾斜。显示角点时采集；自动采集会拍下能增加覆盖率的静止视图。</translation>
    </message>
    <message>
        <source>Capture</source>
        <translation>采集</translation>
    </message>
    <message>
        <source>Remove view</source>
        <translation>移除视图</translation>
    </message>
    <message>
        <source>Auto-capture</source>
        <translation>自动采集</translation>
    </message>
    <message>
        <source> auto</source>
        <translation> 自动</translation>
    </message>
    <message>
        <source>%1: %2 px squares, blur %3 px</source>
        <translation>%1：方格 %2 px，模糊 %3 px</translation>
    </message>
    <message>
        <source>%1 views, %2% of the image covered, tilt %3..%4 / %5..%6 deg, scale x%7. %8</source>
        <translation>%1 个视图，图像覆盖 %2%，倾斜 %3..%4 / %5..%6 deg，缩放 x%7。%8</translation>
    </message>
    <message>
        <source>Enough to calibrate.</source>
        <translation>已足够标定。</translation>
    </message>
</context>
<context>
    <name>sorter::ui::CellPanel</name>
    <message>
        <source>In use: %1. Edit, then Use now to try it on the arm, and Save as... to keep it (a saved cell is the one sorter starts on).</source>
        <translation>使用中：%1。编辑后点“立即使用”在机械臂上试用，点“另存为…”保存（sorter 启动时使用已保存的单元）。</translation>
    </message>
    <message>
        <source>the built-in cell</source>
        <translation>内置单元</translation>
    </message>
    <message>
        <source>Servo map (pulses in us, angles in deg)</source>
        <translation>舵机映射（脉冲单位 us，角度单位 deg）</translation>
    </message>
    <message>
        <source>Channel</source>
        <translation>通道</translation>
    </message>
    <message>
        <source>Pulse at 0</source>
        <translation>0 处脉冲</translation>
    </message>
    <message>
        <source>us / deg</source>
        <translation>us / deg</translation>
    </message>
    <message>
        <source>Pulse min</source>
        <translation>脉冲最小值</translation>
    </message>
    <message>
        <source>Pulse max</source>
        <translation>脉冲最大值</translation>
    </message>
    <message>
        <source>Angle min</source>
        <translation>角度最小值</translation>
    </message>
    <message>
        <source>Angle max</source>
        <translation>角度最大值</translation>
    </message>
    <message>
        <source>Speed / s</source>
        <translation>速度 / s</translation>
    </message>
    <message>
        <source>SSC-32 (channels 0 - 31)</source>
        <translation>SSC-32（通道 0 - 31）</translation>
    </message>
    <message>
        <source>LSC (servo ids 1 - 31)</source>
        <translation>LSC（舵机 ID 1 - 31）</translation>
    </message>
    <message>
        <source>Board</source>
        <translation>控制板</translation>
    </message>
    <message>
        <source>Base</source>
        <translation>底座</translation>
    </message>
    <message>
        <source>Shoulder</source>
        <translation>肩</translation>
    </message>
    <message>
        <source>Elbow</source>
        <translation>肘</translation>
    </message>
    <message>
        <source>Wrist</source>
        <translation>腕</translation>
    </message>
    <message>
        <source>Gripper</source>
        <translation>夹爪</translation>
    </message>
    <message>
        <source>Bins: drop points (base frame)</source>
        <translation>料箱：投放点（底座坐标系）</translation>
    </message>
    <message>
        <source>1 (small)</source>
        <translation>1（小）</translation>
    </message>
    <message>
        <source>2 (medium)</source>
        <translation>2（中）</translation>
    </message>
    <message>
        <source>3 (large)</source>
        <translation>3（大）</translation>
    </message>
    <message>
        <source>x (mm)</source>
        <translation>x (mm)</translation>
    </message>
    <message>
        <source>y (mm)</source>
        <translation>y (mm)</translation>
    </message>
    <message>
        <source>z (mm)</source>
        <translation>z (mm)</translation>
    </message>
    <message>
        <source>Bin radius</source>
        <translation>料箱半径</translation>
    </message>
    <message>
        <source>Arm</source>
        <translation>机械臂</translation>
    </message>
    <message>
        <source>Wait pose (deg)</source>
        <translation>等待位姿（deg）</translation>
    </message>
    <message>
        <source>closed</source>
        <translation>闭合</translation>
    </message>
    <message>
        <source>Gripper open</source>
        <translation>夹爪张开</translation>
    </message>
    <message>
        <source>Approach above</source>
        <translation>接近高度</translation>
    </message>
    <message>
        <source>Base on table</source>
        <translation>底座台面位置</translation>
    </message>
    <message>
        <source>Save as...</source>
        <translation>另存为…</translation>
    </message>
    <message>
        <source>Use now</source>
        <translation>立即使用</translation>
    </message>
    <message>
        <source>Run the arm on this cell from now (while the loop is idle). The arm must be enabled again.</source>
        <translation>从现在起机械臂按此单元运行（须在循环空闲时）。机械臂需重新使能。</translation>
    </message>
    <message>
        <source>Revert to the cell in use</source>
        <translation>还原为使用中的单元</translation>
    </message>
    <message>
        <source>Back to the cell in use.</source>
        <translation>已恢复为使用中的单元。</translation>
    </message>
    <message>
        <source>Not used: %1. Correct it and try again.</source>
        <translation>未使用：%1。请更正后重试。</translation>
    </message>
    <message>
        <source>Handing the cell to the arm...</source>
        <translation>正在将单元交给机械臂…</translation>
    </message>
    <message>
        <source>In use now: the cell as edited here. Enable the arm again (Connection tab). Save as... keeps it; until then sorter starts on the saved one.</source>
        <translation>现在使用：此处编辑的单元。请重新使能机械臂（“连接”选项卡）。“另存为…”可保存它；在此之前 sorter 仍以已保存的单元启动。</translation>
    </message>
    <message>
        <source>Not used: %1.</source>
        <translation>未使用：%1。</translation>
    </message>
    <message>
        <source>Not saved: %1. Correct it and save again.</source>
        <translation>未保存：%1。请更正后再次保存。</translation>
    </message>
    <message>
        <source>Saved to %1. The arm runs on it from the next start of sorter (the path is remembered); in use until then: %2.</source>
        <translation>已保存到 %1。下次启动 sorter 时机械臂按其运行（路径会被记住）；在此之前使用：%2。</translation>
    </message>
    <message>
        <source>Save the cell file</source>
        <translation>保存单元文件</translation>
    </message>
    <message>
        <source>Cell files (*.yaml *.yml)</source>
        <translation>单元文件 (*.yaml *.yml)</translation>
    </message>
</context>
<context>
    <name>sorter::ui::CellView</name>
    <message>
        <source>Top view (table, mm)</source>
        <translation>俯视图（台面，mm）</translation>
    </message>
    <message>
        <source>Side view (arm&apos;s plane)</source>
        <translation>侧视图（机械臂平面）</translation>
    </message>
</context>
<context>
    <name>sorter::ui::ColourTeacher</name>
    <message>
        <source>Colour classes, taught by example</source>
        <translation>颜色类别（示例教学）</translation>
    </message>
    <message>
        <source>Label fruit by clicking</source>
        <translation>点击水果进行标注</translation>
    </message>
    <message>
        <source>While on, a click on a fruit in the live view labels it with the class chosen here</source>
        <translation>开启时，在实时画面中点击水果，即以此处所选类别标注该水果</translation>
    </message>
    <message>
        <source>Apply the fitted bounds</source>
        <translation>应用拟合的边界</translation>
    </message>
    <message>
        <source>Clear the samples</source>
        <translation>清除样本</translation>
    </message>
    <message>
        <source>That fruit&apos;s skin could not be measured: click another</source>
        <translation>无法测量该水果的表皮：请点击另一个</translation>
    </message>
    <message>
        <source>Labelled %1: its skin&apos;s hue %2 deg</source>
        <translation>已标注为%1：其表皮色相 %2 deg</translation>
    </message>
    <message>
        <source>Samples: %1</source>
        <translation>样本：%1</translation>
    </message>
    <message>
        <source>In use: %1
Fitted: %2</source>
        <translation>使用中：%1
拟合：%2</translation>
    </message>
</context>
<context>
    <name>sorter::ui::ConnectionPanel</name>
    <message>
        <source>simulated controller</source>
        <translation>仿真控制器</translation>
    </message>
    <message>
        <source>Camera</source>
        <translation>相机</translation>
    </message>
    <message>
        <source>Synthetic (simulation)</source>
        <translation>合成（仿真）</translation>
    </message>
    <message>
        <source>Camera device</source>
        <translation>相机设备</translation>
    </message>
    <message>
        <source>Video file</source>
        <translation>视频文件</translation>
    </message>
    <message>
        <source>Image folder</source>
        <translation>图像文件夹</translation>
    </message>
    <message>
        <source>0, /dev/video0, a file or a folder</source>
        <translation>0、/dev/video0、文件或文件夹</translation>
    </message>
    <message>
        <source>Source</source>
        <translation>来源</translation>
    </message>
    <message>
        <source>Device / path</source>
        <translation>设备 / 路径</translation>
    </message>
    <message>
        <source>State</source>
        <translation>状态</translation>
    </message>
    <message>
        <source>Lock exposure, gain and white balance</source>
        <translation>锁定曝光、增益和白平衡</translation>
    </message>
    <message>
        <source>Automatic exposure makes a fruit&apos;s outline grow and shrink with the light, and so its grade. Applies to camera devices (V4L2).</source>
        <translation>自动曝光会使水果轮廓随光线变大变小，等级也随之变化。适用于相机设备（V4L2）。</translation>
    </message>
    <message>
        <source>as found</source>
        <translation>保持原值</translation>
    </message>
    <message>
        <source> x 100 us</source>
        <translation> x 100 us</translation>
    </message>
    <message>
        <source> K</source>
        <translation> K</translation>
    </message>
    <message>
        <source>Exposure</source>
        <translation>曝光</translation>
    </message>
    <message>
        <source>Gain</source>
        <translation>增益</translation>
    </message>
    <message>
        <source>White balance</source>
        <translation>白平衡</translation>
    </message>
    <message>
        <source>Controls</source>
        <translation>控制项</translation>
    </message>
    <message>
        <source>Servo controller</source>
        <translation>舵机控制器</translation>
    </message>
    <message>
        <source>/dev/ttyUSB0, /dev/serial/by-id/..., or a pty</source>
        <translation>/dev/ttyUSB0、/dev/serial/by-id/... 或 pty</translation>
    </message>
    <message>
        <source>Pick a port found on this computer, or type any device path (a pseudo-terminal from sorter-cli servo-sim included); Connect checks it.</source>
        <translation>选择本机上找到的串口，或输入任意设备路径（包括 sorter-cli servo-sim 创建的伪终端）；“连接”会检查它。</translation>
    </message>
    <message>
        <source>Refresh</source>
        <translation>刷新</translation>
    </message>
    <message>
        <source>Controller</source>
        <translation>控制器</translation>
    </message>
    <message>
        <source>Port</source>
        <translation>串口</translation>
    </message>
    <message>
        <source>Baud rate</source>
        <translation>波特率</translation>
    </message>
    <message>
        <source>Last message</source>
        <translation>最近消息</translation>
    </message>
    <message>
        <source>Apply sources</source>
        <translation>应用来源</translation>
    </message>
    <message>
        <source>Connect</source>
        <translation>连接</translation>
    </message>
    <message>
        <source>Connect to the controller named above (a changed port or kind is applied first).</source>
        <translation>连接到上面指定的控制器（会先应用已更改的串口或类型）。</translation>
    </message>
    <message>
        <source>Disconnect</source>
        <translation>断开</translation>
    </message>
    <message>
        <source>Enable</source>
        <translation>使能</translation>
    </message>
    <message>
        <source>%1
Warning: %2</source>
        <translation>%1
警告：%2</translation>
    </message>
</context>
<context>
    <name>sorter::ui::GradeTableEditor</name>
    <message>
        <source>Grade</source>
        <translation>等级</translation>
    </message>
    <message>
        <source>From (≥)</source>
        <translation>起始 (≥)</translation>
    </message>
    <message>
        <source>To (&lt;)</source>
        <translation>截止 (&lt;)</translation>
    </message>
    <message>
        <source>Bin</source>
        <translation>料箱</translation>
    </message>
    <message>
        <source>Colour</source>
        <translation>颜色</translation>
    </message>
    <message>
        <source>Add grade</source>
        <translation>添加等级</translation>
    </message>
    <message>
        <source>Remove grade</source>
        <translation>删除等级</translation>
    </message>
    <message>
        <source>Open table...</source>
        <translation>打开等级表…</translation>
    </message>
    <message>
        <source>Open a grade table</source>
        <translation>打开等级表</translation>
    </message>
    <message>
        <source>Grade tables (*.yaml *.yml);;All files (*)</source>
        <translation>等级表 (*.yaml *.yml);;所有文件 (*)</translation>
    </message>
    <message>
        <source>no limit</source>
        <translation>无限制</translation>
    </message>
    <message>
        <source>Overlay colour of &apos;%1&apos;</source>
        <translation>“%1”的叠加颜色</translation>
    </message>
    <message>
        <source>Table &apos;%1&apos;: %2 grades into %3 bins</source>
        <translation>等级表“%1”：%2 个等级，分入 %3 个料箱</translation>
    </message>
    <message>
        <source>&apos;%1&apos; from</source>
        <translation>“%1”起始</translation>
    </message>
    <message>
        <source>Select a grade</source>
        <translation>请选择一个等级</translation>
    </message>
    <message>
        <source>grade %1 has no name</source>
        <translation>等级 %1 没有名称</translation>
    </message>
    <message>
        <source>&apos;%1&apos;: From must be below To</source>
        <translation>“%1”：起始必须小于截止</translation>
    </message>
    <message>
        <source>&apos;%1&apos; begins at %2 mm, before &apos;%3&apos; ends (%4 mm): grades must not overlap</source>
        <translation>“%1”从 %2 mm 开始，早于“%3”的结束 (%4 mm)：等级不得重叠</translation>
    </message>
    <message>
        <source>Ripeness</source>
        <translation>成熟度</translation>
    </message>
    <message>
        <source>The colour this grade takes: any, a run of USDA stages (tomatoes) or a range of the colour index CCI (oranges). Click to change.</source>
        <translation>此等级所取的颜色：任意、一段 USDA 成熟阶段（番茄）或一段色泽指数 CCI（橙子）。点击修改。</translation>
    </message>
    <message>
        <source>Ripeness of &apos;%1&apos;</source>
        <translation>“%1”的成熟度</translation>
    </message>
    <message>
        <source>Any colour (by size alone)</source>
        <translation>任意颜色（只按大小）</translation>
    </message>
    <message>
        <source>USDA stages from</source>
        <translation>USDA 成熟阶段从</translation>
    </message>
    <message>
        <source>Colour index (CCI) from</source>
        <translation>色泽指数（CCI）从</translation>
    </message>
    <message>
        <source>to</source>
        <translation>到</translation>
    </message>
    <message>
        <source>below</source>
        <translation>低于</translation>
    </message>
    <message>
        <source>the first stage must not be riper than the last</source>
        <translation>起始阶段不能比结束阶段更熟</translation>
    </message>
    <message>
        <source>the lower CCI bound must be below the upper</source>
        <translation>CCI 下限必须低于上限</translation>
    </message>
    <message>
        <source>Takes: %1</source>
        <translation>取：%1</translation>
    </message>
    <message>
        <source>give at least one CCI bound (or choose Any colour)</source>
        <translation>请至少给出一个 CCI 界限（或选择任意颜色）</translation>
    </message>
</context>
<context>
    <name>sorter::ui::GradingPanel</name>
    <message>
        <source>Paper: sensor area S (mm²)</source>
        <translation>论文：传感器面积 S（mm²）</translation>
    </message>
    <message>
        <source>Physical: diameter (mm)</source>
        <translation>物理：直径（mm）</translation>
    </message>
    <message>
        <source>Profile</source>
        <translation>配置</translation>
    </message>
    <message>
        <source>Mode</source>
        <translation>模式</translation>
    </message>
    <message>
        <source> (The grade table edit that was not applied has been dropped.)</source>
        <translation>（未应用的等级表修改已丢弃。）</translation>
    </message>
    <message>
        <source>bin %1</source>
        <translation>料箱 %1</translation>
    </message>
    <message>
        <source>bin %1 takes %2</source>
        <translation>料箱 %1 接收 %2</translation>
    </message>
    <message>
        <source>no grade</source>
        <translation>无等级</translation>
    </message>
    <message>
        <source>The paper&apos;s eq. (19): S = N dx dy; S &lt; G small (red), G ≤ S ≤ M medium (green), S &gt; M large (blue). The histogram draws G and M as the diameters they mean for a fruit on the optical axis at the camera&apos;s height.</source>
        <translation>论文 eq. (19)：S = N dx dy；S &lt; G 为小（红），G ≤ S ≤ M 为中（绿），S &gt; M 为大（蓝）。直方图将 G 和 M 绘制为相机高度下位于光轴上的水果所对应的直径。</translation>
    </message>
    <message>
        <source>Equatorial diameter, whatever the camera&apos;s height. Fruit outside every grade stay on the table. The slider moves the selected grade&apos;s lower bound.</source>
        <translation>赤道直径，与相机高度无关。超出所有等级的水果留在台面上。滑块调整所选等级的下限。</translation>
    </message>
    <message>
        <source>Applied: %1 grades. A fruit outside every grade stays on the table.</source>
        <translation>已应用：%1 个等级。超出所有等级的水果留在台面上。</translation>
    </message>
    <message>
        <source>Not applied: %1. The grading in use stays as it was.</source>
        <translation>未应用：%1。当前分级保持不变。</translation>
    </message>
    <message>
        <source>G must stay below M: %1</source>
        <translation>G 必须小于 M：%1</translation>
    </message>
    <message>
        <source>diameter (mm)</source>
        <translation>直径（mm）</translation>
    </message>
    <message>
        <source>diameter (mm); G and M at %1 mm</source>
        <translation>直径（mm）；G 和 M 按 %1 mm 高度</translation>
    </message>
    <message>
        <source>Histogram of the fruit&apos;s diameter</source>
        <translation>直方图：水果直径</translation>
    </message>
    <message>
        <source>Histogram of the skin&apos;s hue (colour classes)</source>
        <translation>直方图：表皮色相（颜色类别）</translation>
    </message>
    <message>
        <source>skin hue (deg): the colour classes&apos; bounds</source>
        <translation>表皮色相（deg）：颜色类别的边界</translation>
    </message>
</context>
<context>
    <name>sorter::ui::JogPanel</name>
    <message>
        <source>Joints (deg)</source>
        <translation>关节（deg）</translation>
    </message>
    <message>
        <source>Base</source>
        <translation>底座</translation>
    </message>
    <message>
        <source>Shoulder</source>
        <translation>肩</translation>
    </message>
    <message>
        <source>Elbow</source>
        <translation>肘</translation>
    </message>
    <message>
        <source>Wrist</source>
        <translation>腕</translation>
    </message>
    <message>
        <source>Gripper</source>
        <translation>夹爪</translation>
    </message>
    <message>
        <source>Cartesian (base frame)</source>
        <translation>笛卡尔（底座坐标系）</translation>
    </message>
    <message>
        <source>X (mm)</source>
        <translation>X (mm)</translation>
    </message>
    <message>
        <source>Y (mm)</source>
        <translation>Y (mm)</translation>
    </message>
    <message>
        <source>Z (mm)</source>
        <translation>Z (mm)</translation>
    </message>
    <message>
        <source>Pitch (deg)</source>
        <translation>俯仰角（deg）</translation>
    </message>
    <message>
        <source>Go (IK)</source>
        <translation>移动（IK）</translation>
    </message>
    <message>
        <source>Home</source>
        <translation>回原位</translation>
    </message>
    <message>
        <source>Solving...</source>
        <translation>正在求解…</translation>
    </message>
    <message>
        <source>Pose unknown: %1</source>
        <translation>位姿未知：%1</translation>
    </message>
    <message>
        <source>Pose: q = (%1, %2, %3, %4) deg, gripper %5 deg
Tool at (%6, %7, %8) mm, pitch %9 deg</source>
        <translation>位姿：q = (%1, %2, %3, %4) deg，夹爪 %5 deg
工具位于 (%6, %7, %8) mm，俯仰角 %9 deg</translation>
    </message>
</context>
<context>
    <name>sorter::ui::LiveView</name>
    <message>
        <source>No frame yet: connect a camera</source>
        <translation>尚无帧：请连接相机</translation>
    </message>
    <message>
        <source>flagged</source>
        <translation>已标记</translation>
    </message>
    <message>
        <source>ungraded</source>
        <translation>未分级</translation>
    </message>
    <message>
        <source>%1 fps   detect %2 ms   frame %3   %4 fruit   zoom %5x</source>
        <translation>%1 fps   检测 %2 ms   第 %3 帧   %4 个水果   缩放 %5x</translation>
    </message>
    <message>
        <source>%1   last frame %2</source>
        <translation>%1   最后一帧 %2</translation>
    </message>
    <message>
        <source>green</source>
        <translation>绿熟</translation>
    </message>
    <message>
        <source>breakers</source>
        <translation>破色</translation>
    </message>
    <message>
        <source>turning</source>
        <translation>转色</translation>
    </message>
    <message>
        <source>pink</source>
        <translation>粉红</translation>
    </message>
    <message>
        <source>light red</source>
        <translation>浅红</translation>
    </message>
    <message>
        <source>red</source>
        <translation>红熟</translation>
    </message>
    <message>
        <source>grey card</source>
        <translation>灰卡</translation>
    </message>
</context>
<context>
    <name>sorter::ui::LogPanel</name>
    <message>
        <source>Log, from level</source>
        <translation>日志，最低级别</translation>
    </message>
    <message>
        <source>debug</source>
        <translation>调试</translation>
    </message>
    <message>
        <source>info</source>
        <translation>信息</translation>
    </message>
    <message>
        <source>warning</source>
        <translation>警告</translation>
    </message>
    <message>
        <source>error</source>
        <translation>错误</translation>
    </message>
</context>
<context>
    <name>sorter::ui::MainWindow</name>
    <message>
        <source>Sorter - fruit sorting cell</source>
        <translation>Sorter - 水果分拣单元</translation>
    </message>
    <message>
        <source>Run</source>
        <translation>运行</translation>
    </message>
    <message>
        <source>Grading</source>
        <translation>分级</translation>
    </message>
    <message>
        <source>Jog</source>
        <translation>点动</translation>
    </message>
    <message>
        <source>Connection</source>
        <translation>连接</translation>
    </message>
    <message>
        <source>Model</source>
        <translation>模型</translation>
    </message>
    <message>
        <source>Cell</source>
        <translation>单元</translation>
    </message>
    <message>
        <source>Records</source>
        <translation>记录</translation>
    </message>
    <message>
        <source>cell file saved to %1; the arm runs on it from the next start</source>
        <translation>单元文件已保存到 %1；机械臂从下次开始时使用它</translation>
    </message>
    <message>
        <source>Log</source>
        <translation>日志</translation>
    </message>
    <message>
        <source>frame %1 at %2 fps</source>
        <translation>第 %1 帧，%2 fps</translation>
    </message>
    <message>
        <source>%1 fps, detection %2 ms</source>
        <translation>%1 fps，检测 %2 ms</translation>
    </message>
    <message>
        <source>%1 (nothing to lock)</source>
        <translation>%1（无可锁定项）</translation>
    </message>
    <message>
        <source>profile not loaded: %1</source>
        <translation>配置未加载：%1</translation>
    </message>
    <message>
        <source>calibration not applied: %1</source>
        <translation>标定未应用：%1</translation>
    </message>
    <message>
        <source>grade table not opened: %1</source>
        <translation>等级表未打开：%1</translation>
    </message>
    <message>
        <source>Start</source>
        <translation>开始</translation>
    </message>
    <message>
        <source>Sort until the table is clear</source>
        <translation>分拣直到台面清空</translation>
    </message>
    <message>
        <source>Pause</source>
        <translation>暂停</translation>
    </message>
    <message>
        <source>Hold after the current move</source>
        <translation>当前动作结束后暂停</translation>
    </message>
    <message>
        <source>Stop</source>
        <translation>停止</translation>
    </message>
    <message>
        <source>Stop after the current fruit</source>
        <translation>当前水果完成后停止</translation>
    </message>
    <message>
        <source>Step</source>
        <translation>单步</translation>
    </message>
    <message>
        <source>Sort one fruit</source>
        <translation>分拣一个水果</translation>
    </message>
    <message>
        <source>Re-arm</source>
        <translation>重新使能</translation>
    </message>
    <message>
        <source>After an E-STOP or a fault: enable the arm again</source>
        <translation>急停或故障后：重新使能机械臂</translation>
    </message>
    <message>
        <source>Drop 6 fruit</source>
        <translation>放入 6 个水果</translation>
    </message>
    <message>
        <source>Simulation: a new batch on the table</source>
        <translation>仿真：在台面上放一批新水果</translation>
    </message>
    <message>
        <source>Calibrate camera...</source>
        <translation>标定相机…</translation>
    </message>
    <message>
        <source>The calibration wizard, on the camera chosen in Connection (in simulation, a rendered board)</source>
        <translation>标定向导，使用“连接”中选择的相机（仿真时使用渲染的标定板）</translation>
    </message>
    <message>
        <source>E-STOP  (Esc)</source>
        <translation>急停  (Esc)</translation>
    </message>
    <message>
        <source>the arm runs on the edited cell now; enable it again</source>
        <translation>机械臂现已使用编辑后的单元；请重新使能</translation>
    </message>
    <message>
        <source>cell not used: %1</source>
        <translation>单元未使用：%1</translation>
    </message>
    <message>
        <source>calibration %1 applied (RMS %2 px%3)</source>
        <translation>标定 %1 已应用（RMS %2 px%3）</translation>
    </message>
    <message>
        <source>, with the table pose</source>
        <translation>，含台面位姿</translation>
    </message>
    <message>
        <source>Started with problems: %1 (see the Log)</source>
        <translation>启动时有问题：%1（见日志）</translation>
    </message>
    <message numerus="yes">
        <source>%n profile(s) from %1</source>
        <translation>
            <numerusform>%n 个配置，来自 %1</numerusform>
        </translation>
    </message>
    <message>
        <source>profile left out: %1 (fix or remove the file; the other profiles and the defaults are in use)</source>
        <translation>配置被忽略：%1（请修正或删除该文件；其他配置和默认值仍在使用）</translation>
    </message>
    <message>
        <source>profile</source>
        <translation>配置</translation>
    </message>
    <message>
        <source>grade table &apos;%1&apos; (%2 grades) from %3</source>
        <translation>等级表“%1”（%2 个等级），来自 %3</translation>
    </message>
    <message>
        <source>profile &apos;%1&apos; (%2): %3 grading</source>
        <translation>配置“%1”（%2）：%3 分级</translation>
    </message>
    <message>
        <source>profile names are letters, digits, spaces, - and _</source>
        <translation>配置名只能包含字母、数字、空格、- 和 _</translation>
    </message>
    <message>
        <source>profile not saved: %1</source>
        <translation>配置未保存：%1</translation>
    </message>
    <message>
        <source>profile &apos;%1&apos; saved to %2</source>
        <translation>配置“%1”已保存到 %2</translation>
    </message>
    <message>
        <source>calibration wizard not opened: %1</source>
        <translation>标定向导未打开：%1</translation>
    </message>
    <message>
        <source>calibration saved to %1</source>
        <translation>标定已保存到 %1</translation>
    </message>
    <message>
        <source>E-STOP pressed</source>
        <translation>已按下急停</translation>
    </message>
    <message>
        <source>Loop: %1</source>
        <translation>循环：%1</translation>
    </message>
    <message>
        <source>Arm: %1</source>
        <translation>机械臂：%1</translation>
    </message>
    <message>
        <source>Jogging needs the arm enabled and the loop idle or paused (now: arm %1, loop %2).</source>
        <translation>点动需要机械臂已使能且循环为空闲或已暂停（当前：机械臂 %1，循环 %2）。</translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation>文件(&amp;F)</translation>
    </message>
    <message>
        <source>Open profile...</source>
        <translation>打开配置…</translation>
    </message>
    <message>
        <source>Open a fruit profile</source>
        <translation>打开水果配置</translation>
    </message>
    <message>
        <source>Profiles (*.yaml *.yml);;All files (*)</source>
        <translation>配置 (*.yaml *.yml);;所有文件 (*)</translation>
    </message>
    <message>
        <source>Save profile as...</source>
        <translation>配置另存为…</translation>
    </message>
    <message>
        <source>Save the profile</source>
        <translation>保存配置</translation>
    </message>
    <message>
        <source>Name of the profile:</source>
        <translation>配置名称：</translation>
    </message>
    <message>
        <source>Open grade table...</source>
        <translation>打开等级表…</translation>
    </message>
    <message>
        <source>Open a grade table</source>
        <translation>打开等级表</translation>
    </message>
    <message>
        <source>Grade tables (*.yaml *.yml);;All files (*)</source>
        <translation>等级表 (*.yaml *.yml);;所有文件 (*)</translation>
    </message>
    <message>
        <source>Open calibration...</source>
        <translation>打开标定…</translation>
    </message>
    <message>
        <source>Open a camera calibration</source>
        <translation>打开相机标定</translation>
    </message>
    <message>
        <source>Calibrations (*.yaml *.yml);;All files (*)</source>
        <translation>标定 (*.yaml *.yml);;所有文件 (*)</translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>退出(&amp;Q)</translation>
    </message>
    <message>
        <source>&amp;Cell</source>
        <translation>单元(&amp;C)</translation>
    </message>
    <message>
        <source>E-STOP</source>
        <translation>急停</translation>
    </message>
    <message>
        <source>Locate the arm...</source>
        <translation>定位机械臂…</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>视图(&amp;V)</translation>
    </message>
    <message>
        <source>&amp;Help</source>
        <translation>帮助(&amp;H)</translation>
    </message>
    <message>
        <source>Operator&apos;s guide</source>
        <translation>操作员指南</translation>
    </message>
    <message>
        <source>About Sorter</source>
        <translation>关于 Sorter</translation>
    </message>
    <message>
        <source>The guide is missing from this build; see README.md.</source>
        <translation>此版本缺少指南；请参阅 README.md。</translation>
    </message>
    <message>
        <source>&lt;h3&gt;Sorter %1&lt;/h3&gt;&lt;p&gt;The operator application of a machine-vision fruit-sorting cell.&lt;/p&gt;&lt;p&gt;Built with:&lt;/p&gt;&lt;ul&gt;&lt;li&gt;Qt %2 (LGPL 3)&lt;/li&gt;&lt;li&gt;OpenCV %3 (Apache 2.0)&lt;/li&gt;&lt;li&gt;Eigen %4.%5.%6 (MPL 2.0)&lt;/li&gt;&lt;li&gt;SQLite, through Qt SQL (public domain)&lt;/li&gt;&lt;/ul&gt;</source>
        <translation>&lt;h3&gt;Sorter %1&lt;/h3&gt;&lt;p&gt;机器视觉水果分拣单元的操作员应用程序。&lt;/p&gt;&lt;p&gt;构建使用：&lt;/p&gt;&lt;ul&gt;&lt;li&gt;Qt %2 (LGPL 3)&lt;/li&gt;&lt;li&gt;OpenCV %3 (Apache 2.0)&lt;/li&gt;&lt;li&gt;Eigen %4.%5.%6 (MPL 2.0)&lt;/li&gt;&lt;li&gt;SQLite，通过 Qt SQL（公有领域）&lt;/li&gt;&lt;/ul&gt;</translation>
    </message>
    <message>
        <source>Quit Sorter</source>
        <translation>退出 Sorter</translation>
    </message>
    <message>
        <source>The arm is sorting. Stop it where it is, and quit?</source>
        <translation>机械臂正在分拣。就地停止并退出？</translation>
    </message>
    <message>
        <source>quit cancelled: the sort goes on</source>
        <translation>已取消退出：分拣继续</translation>
    </message>
    <message>
        <source>window closed (%1)</source>
        <translation>窗口已关闭（%1）</translation>
    </message>
    <message>
        <source>no frames for %1 s</source>
        <translation>%1 s 内无帧</translation>
    </message>
    <message>
        <source>STOPPED  (Re-arm: Ctrl+R)</source>
        <translation>已停止  (重新使能：Ctrl+R)</translation>
    </message>
    <message>
        <source>quit while sorting</source>
        <translation>分拣中退出</translation>
    </message>
    <message>
        <source>%1: the arm is stopped first</source>
        <translation>%1：先停止机械臂</translation>
    </message>
    <message>
        <source>Save the cell file as...</source>
        <translation>单元文件另存为…</translation>
    </message>
    <message>
        <source>Export the lot as CSV...</source>
        <translation>将批次导出为 CSV…</translation>
    </message>
    <message>
        <source>Save the lot&apos;s report...</source>
        <translation>保存批次报告…</translation>
    </message>
    <message>
        <source>the table&apos;s colour was not calibrated: %1</source>
        <translation>台面颜色未标定：%1</translation>
    </message>
    <message>
        <source>the table&apos;s colour is calibrated: L*a*b* %1, %2, %3; colours are read as under this light from now on</source>
        <translation>台面颜色已标定：L*a*b* %1, %2, %3；此后的颜色均按此光照读取</translation>
    </message>
    <message>
        <source>Calibrate the table&apos;s colour</source>
        <translation>标定台面颜色</translation>
    </message>
    <message>
        <source>grey card not set: %1</source>
        <translation>未设定灰卡：%1</translation>
    </message>
    <message>
        <source>grey card set at (%1, %2), %3 x %4 px: the fruit&apos;s colours are balanced from it while it shows clear</source>
        <translation>灰卡设定在 (%1, %2)，%3 x %4 像素：灰卡无遮挡时，果实的颜色按它校正</translation>
    </message>
    <message>
        <source>grey card not chosen</source>
        <translation>未选择灰卡</translation>
    </message>
    <message>
        <source>Drag a rectangle inside the grey card lying on the table (a right click cancels)</source>
        <translation>在桌上的灰卡内拖出一个矩形（右键取消）</translation>
    </message>
    <message>
        <source>grey card: drag a rectangle inside it in the live view</source>
        <translation>灰卡：在实时画面中于其内拖出一个矩形</translation>
    </message>
    <message>
        <source>the grey card is no longer used: colours are balanced from the table</source>
        <translation>不再使用灰卡：颜色按桌面校正</translation>
    </message>
    <message>
        <source>Use a grey card...</source>
        <translation>使用灰卡...</translation>
    </message>
    <message>
        <source>Stop using the grey card</source>
        <translation>停止使用灰卡</translation>
    </message>
</context>
<context>
    <name>sorter::ui::ModelPanel</name>
    <message>
        <source>Arm (D-H, %1; angles in deg)</source>
        <translation>机械臂（D-H，%1；角度为 deg）</translation>
    </message>
    <message>
        <source>Camera (angles in deg, lengths in mm)</source>
        <translation>相机（角度为 deg，长度为 mm）</translation>
    </message>
    <message>
        <source>Calibration</source>
        <translation>标定</translation>
    </message>
    <message>
        <source>Fit</source>
        <translation>拟合</translation>
    </message>
    <message>
        <source>Intrinsics</source>
        <translation>内参</translation>
    </message>
    <message>
        <source>Placement</source>
        <translation>安装位置</translation>
    </message>
    <message>
        <source>The arm on the table</source>
        <translation>台面上的机械臂</translation>
    </message>
    <message>
        <source>Locate the arm...</source>
        <translation>定位机械臂…</translation>
    </message>
    <message>
        <source>Measure where the arm stands and its servos&apos; zeros with the camera</source>
        <translation>用相机测量机械臂的位置及其舵机零点</translation>
    </message>
    <message>
        <source>Base</source>
        <translation>底座</translation>
    </message>
    <message>
        <source>%1, %2</source>
        <translation>%1，%2</translation>
    </message>
    <message>
        <source>undated</source>
        <translation>无日期</translation>
    </message>
    <message>
        <source>RMS %1 px over %2 views (%3 model)</source>
        <translation>RMS %1 px，共 %2 个视图（%3模型）</translation>
    </message>
    <message>
        <source>; projection uncertainty %1 px at worst, %2 px RMS</source>
        <translation>；投影不确定度最大 %1 px，RMS %2 px</translation>
    </message>
    <message>
        <source> (%1 mm on the table at worst)</source>
        <translation>（台面上最大 %1 mm）</translation>
    </message>
    <message>
        <source>none: the camera&apos;s nominal model (%1)</source>
        <translation>无：相机的标称模型（%1）</translation>
    </message>
    <message>
        <source>generic</source>
        <translation>通用</translation>
    </message>
    <message>
        <source>the paper&apos;s</source>
        <translation>论文</translation>
    </message>
    <message>
        <source>not calibrated: run the calibration wizard (Camera calibration)</source>
        <translation>未标定：请运行标定向导（相机标定）</translation>
    </message>
    <message>
        <source>%1 x %2 px; fc %3, %4 px; cc %5, %6 px; kc %7, %8, %9, %10, %11</source>
        <translation>%1 x %2 px；fc %3, %4 px；cc %5, %6 px；kc %7, %8, %9, %10, %11</translation>
    </message>
    <message>
        <source>%1 mm above the table%2</source>
        <translation>台面上方 %1 mm%2</translation>
    </message>
    <message>
        <source> (measured: table pose)</source>
        <translation>（实测：台面位姿）</translation>
    </message>
    <message>
        <source> (nominal)</source>
        <translation>（标称）</translation>
    </message>
    <message>
        <source>x %1 mm, y %2 mm, yaw %3 deg; height %4 mm, tilt %5, %6 deg</source>
        <translation>x %1 mm，y %2 mm，偏航 %3 deg；高度 %4 mm，倾斜 %5, %6 deg</translation>
    </message>
    <message>
        <source>%1, by %2 (%3 used, fit %4 %5); held out: %6 mm RMS, %7 mm at worst. %8</source>
        <translation>%1，由 %2 完成（使用 %3 个，拟合 %4 %5）；留出验证：RMS %6 mm，最大 %7 mm。%8</translation>
    </message>
    <message>
        <source>not measured: the base&apos;s place is as typed in the cell file, and the servos&apos; zeros are taken on trust</source>
        <translation>未测量：底座位置取自单元文件中的输入值，舵机零点未经验证</translation>
    </message>
</context>
<context>
    <name>sorter::ui::PaperThresholds</name>
    <message>
        <source>G (small below)</source>
        <translation>G（低于为小）</translation>
    </message>
    <message>
        <source>M (large above)</source>
        <translation>M（高于为大）</translation>
    </message>
</context>
<context>
    <name>sorter::ui::ProfileChooser</name>
    <message>
        <source>(none: the grading as set here)</source>
        <translation>（无：使用此处设置的分级）</translation>
    </message>
    <message>
        <source>Save as...</source>
        <translation>另存为…</translation>
    </message>
    <message>
        <source>Save profile</source>
        <translation>保存配置</translation>
    </message>
    <message>
        <source>Profile name (e.g. tomato):</source>
        <translation>配置名称（例如 tomato）：</translation>
    </message>
</context>
<context>
    <name>sorter::ui::RecordsPanel</name>
    <message>
        <source>Lot report</source>
        <translation>批次报告</translation>
    </message>
    <message>
        <source>#</source>
        <translation>#</translation>
    </message>
    <message>
        <source>time</source>
        <translation>时间</translation>
    </message>
    <message>
        <source>diameter mm</source>
        <translation>直径 mm</translation>
    </message>
    <message>
        <source>grade</source>
        <translation>等级</translation>
    </message>
    <message>
        <source>bin</source>
        <translation>料箱</translation>
    </message>
    <message>
        <source>outcome</source>
        <translation>结果</translation>
    </message>
    <message>
        <source>tries</source>
        <translation>尝试次数</translation>
    </message>
    <message>
        <source>cycle s</source>
        <translation>周期 s</translation>
    </message>
    <message>
        <source>reason</source>
        <translation>原因</translation>
    </message>
    <message>
        <source>Last records</source>
        <translation>最近记录</translation>
    </message>
    <message>
        <source>lot</source>
        <translation>批次</translation>
    </message>
    <message>
        <source>name</source>
        <translation>名称</translation>
    </message>
    <message>
        <source>grower</source>
        <translation>种植者</translation>
    </message>
    <message>
        <source>variety</source>
        <translation>品种</translation>
    </message>
    <message>
        <source>opened</source>
        <translation>开启</translation>
    </message>
    <message>
        <source>closed</source>
        <translation>关闭</translation>
    </message>
    <message>
        <source>Lots</source>
        <translation>批次</translation>
    </message>
    <message>
        <source>Keep a picture of each fruit (about 3 kB each)</source>
        <translation>保存每个水果的图片（每张约 3 kB）</translation>
    </message>
    <message>
        <source>Export CSV...</source>
        <translation>导出 CSV…</translation>
    </message>
    <message>
        <source>Save report...</source>
        <translation>保存报告…</translation>
    </message>
    <message>
        <source>The lot&apos;s report as a PDF to print, or an HTML page</source>
        <translation>批次报告，可存为用于打印的 PDF 或 HTML 页面</translation>
    </message>
    <message>
        <source>Lot</source>
        <translation>批次</translation>
    </message>
    <message>
        <source>e.g. the delivery note&apos;s number</source>
        <translation>例如送货单号</translation>
    </message>
    <message>
        <source>Name</source>
        <translation>名称</translation>
    </message>
    <message>
        <source>Grower</source>
        <translation>种植者</translation>
    </message>
    <message>
        <source>Variety</source>
        <translation>品种</translation>
    </message>
    <message>
        <source>Note</source>
        <translation>备注</translation>
    </message>
    <message>
        <source>Start lot</source>
        <translation>开始批次</translation>
    </message>
    <message>
        <source>Every fruit from now on is recorded in this lot</source>
        <translation>此后每个水果都记入此批次</translation>
    </message>
    <message>
        <source>Close lot</source>
        <translation>关闭批次</translation>
    </message>
    <message>
        <source>Fruit go to the day&apos;s lot until another lot is started</source>
        <translation>开始另一批次前，水果记入当日批次</translation>
    </message>
    <message>
        <source>No records are kept in this session (started with --no-records). Start the application without it to keep a record of every fruit.</source>
        <translation>本次会话不保存记录（以 --no-records 启动）。不带该选项启动应用程序即可记录每个水果。</translation>
    </message>
    <message>
        <source>Records: %1</source>
        <translation>记录: %1</translation>
    </message>
    <message>
        <source>&lt;b&gt;Records are not being written.&lt;/b&gt; %1</source>
        <translation>&lt;b&gt;记录未在写入。&lt;/b&gt;%1</translation>
    </message>
    <message>
        <source> %1 record(s) wait to be written.</source>
        <translation> %1 条记录等待写入。</translation>
    </message>
    <message>
        <source>&lt;br&gt;Line server: %1 (%2 to send).</source>
        <translation>&lt;br&gt;产线服务器：%1（%2 条待发送）。</translation>
    </message>
    <message>
        <source>&lt;br&gt;&lt;b&gt;Line server away:&lt;/b&gt; %1 record(s) wait to be sent to %2.</source>
        <translation>&lt;br&gt;&lt;b&gt;产线服务器离线：&lt;/b&gt;%1 条记录等待发送到 %2。</translation>
    </message>
    <message>
        <source>no lot yet</source>
        <translation>尚无批次</translation>
    </message>
    <message>
        <source>lot %1, %2%3: %4 fruit since %5</source>
        <translation>批次 %1，%2%3：自 %5 起 %4 个水果</translation>
    </message>
    <message>
        <source> (%1)</source>
        <translation>（%1）</translation>
    </message>
    <message>
        <source>open</source>
        <translation>未关闭</translation>
    </message>
    <message>
        <source>Export the lot&apos;s records</source>
        <translation>导出批次记录</translation>
    </message>
    <message>
        <source>CSV (*.csv)</source>
        <translation>CSV (*.csv)</translation>
    </message>
    <message>
        <source>Exporting lot %1 to %2...</source>
        <translation>正在将批次 %1 导出到 %2…</translation>
    </message>
    <message>
        <source>Save the lot&apos;s report</source>
        <translation>保存批次报告</translation>
    </message>
    <message>
        <source>PDF (*.pdf);;HTML page (*.html *.htm)</source>
        <translation>PDF (*.pdf);;HTML 页面 (*.html *.htm)</translation>
    </message>
    <message>
        <source>Writing the report of lot %1 to %2...</source>
        <translation>正在将批次 %1 的报告写入 %2…</translation>
    </message>
    <message>
        <source>Written: %1</source>
        <translation>已写入: %1</translation>
    </message>
    <message>
        <source>Not written: %1</source>
        <translation>未写入：%1</translation>
    </message>
</context>
<context>
    <name>sorter::ui::ResultsPage</name>
    <message>
        <source>Results</source>
        <translation>结果</translation>
    </message>
    <message>
        <source>What the calibration found.</source>
        <translation>标定得出的结果。</translation>
    </message>
    <message>
        <source>RMS reprojection error per view (px)</source>
        <translation>各视图的 RMS 重投影误差 (px)</translation>
    </message>
    <message>
        <source>Projection uncertainty across the image: one standard deviation, in the worst direction, of where a pixel&apos;s ray is, from the intrinsics&apos; covariance. High where the views did not reach: capture the board there.</source>
        <translation>整幅图像上的投影不确定度：由内参协方差得出的像素射线位置在最差方向上的一个标准差。视图未覆盖处偏高：请在那里采集标定板。</translation>
    </message>
    <message>
        <source>fc = [%1; %2] ± [%3; %4] px
cc = [%5; %6] ± [%7; %8] px
kc = [%9]
RMS %10 px (3 σ shown)</source>
        <translation>fc = [%1; %2] ± [%3; %4] px
cc = [%5; %6] ± [%7; %8] px
kc = [%9]
RMS %10 px（显示 3 σ）</translation>
    </message>
    <message>
        <source> Projection uncertainty: at worst %1 px at (%2, %3), %4 px RMS over the image.</source>
        <translation> 投影不确定度：最差 %1 px，位于 (%2, %3)；全图 RMS %4 px。</translation>
    </message>
    <message>
        <source>Verdict: good. Sub-pixel error and focal length known to better than 1%.</source>
        <translation>结论：良好。亚像素误差，焦距精度优于 1%。</translation>
    </message>
    <message>
        <source>Verdict: usable with care: part of the image is not pinned down.</source>
        <translation>结论：可用但需谨慎：部分图像区域未被约束。</translation>
    </message>
    <message>
        <source> Capture views with the board there.</source>
        <translation> 请将标定板放在那里采集视图。</translation>
    </message>
    <message>
        <source>Verdict: usable with care: RMS %1 px; capture more varied views for a tighter result.</source>
        <translation>结论：可用但需谨慎：RMS %1 px；采集更多样的视图可获得更精确的结果。</translation>
    </message>
    <message>
        <source>No uncertainty map: the calibration has no covariance.</source>
        <translation>无不确定度图：标定结果没有协方差。</translation>
    </message>
    <message>
        <source>The last frame, undistorted</source>
        <translation>最后一帧（去畸变）</translation>
    </message>
    <message>
        <source>RMS</source>
        <translation>RMS</translation>
    </message>
    <message>
        <source>0 - %1+ px, worst %2 px</source>
        <translation>0 - %1+ px，最差 %2 px</translation>
    </message>
</context>
<context>
    <name>sorter::ui::SavePage</name>
    <message>
        <source>Save</source>
        <translation>保存</translation>
    </message>
    <message>
        <source>Written atomically as OpenCV YAML.</source>
        <translation>以 OpenCV YAML 格式原子写入。</translation>
    </message>
    <message>
        <source>Browse...</source>
        <translation>浏览…</translation>
    </message>
    <message>
        <source>Save the calibration</source>
        <translation>保存标定</translation>
    </message>
    <message>
        <source>Calibrations (*.yaml *.yml);;All files (*)</source>
        <translation>标定文件 (*.yaml *.yml);;所有文件 (*)</translation>
    </message>
    <message>
        <source>File</source>
        <translation>文件</translation>
    </message>
    <message>
        <source>Finish saves the calibration%1.</source>
        <translation>“完成”将保存标定%1。</translation>
    </message>
    <message>
        <source> with the table pose</source>
        <translation>及台面位姿</translation>
    </message>
    <message>
        <source>Nothing to save: calibrate first.</source>
        <translation>无可保存内容：请先标定。</translation>
    </message>
    <message>
        <source>Saving to %1...</source>
        <translation>正在保存到 %1…</translation>
    </message>
    <message>
        <source>Saved to %1.</source>
        <translation>已保存到 %1。</translation>
    </message>
</context>
<context>
    <name>sorter::ui::SizeHistogram</name>
    <message>
        <source>fruit</source>
        <translation>水果</translation>
    </message>
    <message>
        <source>diameter (mm)</source>
        <translation>直径（mm）</translation>
    </message>
</context>
<context>
    <name>sorter::ui::StateBanner</name>
    <message>
        <source>E-STOPPED</source>
        <translation>已急停</translation>
    </message>
    <message>
        <source>the emergency stop was pressed</source>
        <translation>急停按钮已按下</translation>
    </message>
    <message>
        <source>Press Re-arm (Ctrl+R) when the arm is clear</source>
        <translation>机械臂周围清空后，按“重新使能”(Ctrl+R)</translation>
    </message>
    <message>
        <source>FAULTED</source>
        <translation>故障</translation>
    </message>
    <message>
        <source>Check the arm, its power and its cable (the log says more), then press Re-arm (Ctrl+R)</source>
        <translation>检查机械臂、其电源和线缆（详见日志），然后按“重新使能”(Ctrl+R)</translation>
    </message>
    <message>
        <source>Running</source>
        <translation>运行中</translation>
    </message>
    <message>
        <source>looking for the next fruit</source>
        <translation>正在寻找下一个水果</translation>
    </message>
    <message>
        <source>picking a fruit</source>
        <translation>正在抓取水果</translation>
    </message>
    <message>
        <source>placing the fruit in its bin</source>
        <translation>正在将水果放入其料箱</translation>
    </message>
    <message>
        <source>going back to the waiting pose</source>
        <translation>正在返回等待位姿</translation>
    </message>
    <message>
        <source>Pause (F6) holds after this move, Stop (F7) ends after this fruit, Esc stops at once</source>
        <translation>“暂停”(F6) 在本次移动后停住，“停止”(F7) 在本个水果后结束，Esc 立即停止</translation>
    </message>
    <message>
        <source>Paused</source>
        <translation>已暂停</translation>
    </message>
    <message>
        <source>Start (F5) goes on, Stop (F7) ends the sort</source>
        <translation>“开始”(F5) 继续，“停止”(F7) 结束分拣</translation>
    </message>
    <message>
        <source>Idle: the arm is not connected</source>
        <translation>空闲：机械臂未连接</translation>
    </message>
    <message>
        <source>Connect it in the Connection tab</source>
        <translation>请在“连接”选项卡中连接</translation>
    </message>
    <message>
        <source>Idle: the arm is not enabled</source>
        <translation>空闲：机械臂未使能</translation>
    </message>
    <message>
        <source>Press Re-arm (Ctrl+R) to enable it</source>
        <translation>按“重新使能”(Ctrl+R) 使能</translation>
    </message>
    <message>
        <source>Idle</source>
        <translation>空闲</translation>
    </message>
    <message>
        <source>Press Start (F5) to sort the table, or Step (F8) for one fruit</source>
        <translation>按“开始”(F5) 分拣整个台面，或按“单步”(F8) 分拣一个水果</translation>
    </message>
    <message>
        <source>%1. %2</source>
        <translation>%1。%2</translation>
    </message>
</context>
<context>
    <name>sorter::ui::StatisticsPanel</name>
    <message>
        <source>tests</source>
        <translation>测试数</translation>
    </message>
    <message>
        <source>positioned</source>
        <translation>已定位</translation>
    </message>
    <message>
        <source>grasped</source>
        <translation>已抓取</translation>
    </message>
    <message>
        <source>sorted</source>
        <translation>已分拣</translation>
    </message>
    <message>
        <source>classified</source>
        <translation>已分类</translation>
    </message>
    <message>
        <source>all</source>
        <translation>全部</translation>
    </message>
    <message>
        <source>rate</source>
        <translation>比率</translation>
    </message>
    <message>
        <source>Reset statistics</source>
        <translation>重置统计</translation>
    </message>
    <message>
        <source>Cycle time: last %1 s, mean %2 s, p95 %3 s.  %4 fruit/min.  Attempts %5, skipped %6 (%8 outside every grade, %9 flagged), grasp height correction %7 mm.</source>
        <translation>周期时间：最近 %1 s，平均 %2 s，p95 %3 s。  %4 个水果/min。  尝试次数 %5，跳过 %6（%8 个超出所有等级，%9 个已标记），抓取高度修正 %7 mm。</translation>
    </message>
    <message>
        <source>%1 %2 (%3 sorted, stage right %4/%5)</source>
        <translation>%1 %2 个（已分拣 %3，阶段正确 %4/%5）</translation>
    </message>
    <message>
        <source>%1 %2 (%3 sorted)</source>
        <translation>%1 %2 个（已分拣 %3）</translation>
    </message>
    <message>
        <source>By stage as measured: %1.</source>
        <translation>按测得的成熟阶段：%1。</translation>
    </message>
    <message>
        <source>Colour index as measured: mean %1, sd %2 over %3 fruit.</source>
        <translation>测得的色泽指数：%3 个果实，均值 %1，标准差 %2。</translation>
    </message>
</context>
<context>
    <name>sorter::ui::TablePage</name>
    <message>
        <source>Table pose</source>
        <translation>台面位姿</translation>
    </message>
    <message>
        <source>Lay the board flat on the table where the fruit lie; the camera&apos;s height and tilt follow from one view. Optional: without it the cell keeps the camera&apos;s placement it has.</source>
        <translation>将标定板平放在台面上水果所在的位置；由一个视图即可得出相机的高度和倾角。可选：若不做，单元保留现有的相机位置。</translation>
    </message>
    <message>
        <source>First corner (ringed) on the table at</source>
        <translation>第一个角点（带圈）在台面上的位置</translation>
    </message>
    <message>
        <source>(table frame; x along the board&apos;s rows of corners)</source>
        <translation>（台面坐标系；x 沿标定板角点的行方向）</translation>
    </message>
    <message>
        <source>Find the board on the table</source>
        <translation>在台面上查找标定板</translation>
    </message>
    <message>
        <source>Lay the board flat on the table with its first corner (ringed) at the position below, then press Find. Or go Next: the table pose is optional.</source>
        <translation>将标定板平放在台面上，使其第一个角点（带圈）位于下方位置，然后按“查找”。也可直接按“下一步”：台面位姿是可选的。</translation>
    </message>
    <message>
        <source>Looking for the board (the simulation lays it on the table)...</source>
        <translation>正在查找标定板（仿真将其放在台面上）…</translation>
    </message>
    <message>
        <source>Looking for the board on the table...</source>
        <translation>正在台面上查找标定板…</translation>
    </message>
    <message>
        <source>Camera %1 mm above the table, tilted %2 deg; board RMS %3 px.</source>
        <translation>相机位于台面上方 %1 mm，倾斜 %2 deg；标定板 RMS %3 px。</translation>
    </message>
    <message>
        <source> On the table, a point is placed to %1 mm at worst, %2 mm RMS (1 sigma, from the intrinsics).</source>
        <translation> 在台面上，点的定位误差最差 %1 mm，RMS %2 mm（1 sigma，由内参得出）。</translation>
    </message>
</context>
</TS>
