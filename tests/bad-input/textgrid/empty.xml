<PHONEME time="0.5" textgrid="empty.TextGrid"/>
